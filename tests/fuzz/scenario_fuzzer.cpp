// libFuzzer target: a scenario file's text, as `fdi simulate --scenario FILE`, `fdi diagnose
// --scenario FILE` and the services' --scenario load it (libfdi/src/scenario/scenario_loader.cpp:
// fdi::scenario::ParseScenario, which LoadScenarioFile calls once the file is read and under
// kMaxScenarioFileBytes), then what the commands do next with a scenario that loaded: the
// pipeline's options (pipeline::OptionsFor), the simulator and a few of its ticks, the FDI
// pipeline over them (small platoons only: the bank's design grows with the vehicle count).
//
// A documented refusal (fdi::InvalidArgument: ScenarioError, FieldError, exit status 2) is a
// normal outcome; anything else that escapes, a crash, a sanitizer report, a hang are findings.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fdi/common/error.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/pipeline/pipeline_options.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace {
constexpr int kMaxVehiclesToRun = 8;  // beyond it only the loading is exercised
constexpr int kTicksToRun = 5;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fdi::scenario::kMaxScenarioFileBytes) return -1;  // LoadScenarioFile refuses it
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fdi::scenario::Scenario sc = fdi::scenario::ParseScenario(text, "fuzz.yaml");
    if (sc.sim.platoon.vehicles() > kMaxVehiclesToRun) return 0;
    const fdi::pipeline::PipelineOptions options = fdi::pipeline::OptionsFor(sc);
    fdi::pipeline::FdiPipeline fdi(options);
    fdi::sim::PlatoonSimulator simulator(sc.sim);
    fdi::pipeline::MonitorFrame frame;
    std::vector<fdi::decision::FdiEvent> events;
    for (int k = 0; k < kTicksToRun && !simulator.done(); ++k) {
      fdi::pipeline::ToMonitorFrame(simulator.Step(), &frame);
      fdi.Step(frame, &events);
    }
  } catch (const fdi::InvalidArgument&) {
    // bad input, refused with a message: exit status 2 in the commands
  }
  return 0;
}
