#include "past_replay.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <string>

namespace fdi::services {

std::unique_ptr<NeighbourReplay> ReplayThePast(const sim::SimulationConfig& config,
                                               const std::vector<int>& neighbours,
                                               std::int64_t late_ticks, double wall_period_s,
                                               const FaultCommands& faults) {
  if (late_ticks <= 0) return nullptr;
  const std::vector<LoggedFault>& entries = faults.log().entries();
  std::string listed;
  for (const LoggedFault& e : entries) {
    listed +=
        fmt::format("{}{} (applied at tick {})", listed.empty() ? "" : "; ", Describe(e), e.tick);
  }
  spdlog::info("run-time faults of the platoon before this join: {} ({} of this vehicle){}{}",
               entries.size(), faults.own_past(), listed.empty() ? "" : ": ", listed);
  if (neighbours.empty()) return nullptr;
  // Beyond the ticks already past, those that pass until the neighbours' live truth arrives
  // (the replay itself, a discovery): 5 s of wall clock.
  const auto margin = static_cast<std::int64_t>(5.0 / wall_period_s);
  const auto start = std::chrono::steady_clock::now();
  auto replay = std::make_unique<NeighbourReplay>(config, neighbours, late_ticks + margin, entries);
  spdlog::info(
      "joined {} ticks after tick 0: the neighbours' past from a local run of the scenario "
      "({} ticks in {:.2f} s, {} run-time faults replayed)",
      late_ticks, replay->ticks(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
      replay->faults_replayed());
  for (const std::string& p : replay->problems()) {
    spdlog::warn("a run-time fault not replayed: {}", p);
  }
  if (late_ticks + margin > NeighbourReplay::kMaxTicks) {
    spdlog::warn(
        "ticks after {} are extrapolated at constant speed until the neighbours' truth arrives",
        NeighbourReplay::kMaxTicks);
  }
  return replay;
}

}  // namespace fdi::services
