// netlab_clock: the clock faults of deploy/netlab.sh's emulated hosts (docs/NETWORK.md, "Clock
// faults in the lab").
//   netlab_clock offset [--samples N] [--count C --every-ms D]
//       CLOCK_REALTIME − CLOCK_MONOTONIC [ns] of this process (C lines, D ms apart; default one).
//       libfaketime (with FAKETIME_DONT_FAKE_MONOTONIC=1) shifts only the realtime clock, and
//       every namespace shares the kernel's monotonic clock, so run under `netlab.sh exec HOST`
//       and outside, the difference is HOST's offset. Of N samples (default 9), the one whose
//       realtime read sits in the shortest monotonic bracket, against the bracket's start:
//       libfaketime reads the real clock first and spends its time (its file) after.
//   netlab_clock stage --file F --offset-ms X [--drift-ppm P] [--step-ms S --step-at-s A]
//       --since-unix-ns T [--period-ms D] [--events LOG --host H]
//       writes libfaketime's offset file F (temp + rename: a reader sees the old or the new
//       content, never a part) with the offset at each moment since T (Unix ns, when the fault
//       was set); once when the offset is constant, else every D ms (default 100) until killed
//       (a drift) or until the step (a step alone). The step, when it happens, is appended to
//       LOG as the lab's other events are.
// Exit status 0, 1 failure, 2 bad usage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "lab_clock.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadUsage = 2;

std::int64_t Now(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::int64_t Offset(int samples) {
  std::int64_t best_bracket = INT64_MAX;
  std::int64_t best = 0;
  for (int i = 0; i < samples; ++i) {
    const std::int64_t m0 = Now(CLOCK_MONOTONIC);
    const std::int64_t r = Now(CLOCK_REALTIME);
    const std::int64_t m1 = Now(CLOCK_MONOTONIC);
    if (m1 - m0 < best_bracket) {
      best_bracket = m1 - m0;
      best = r - m0;
    }
  }
  return best;
}

// `count` lines, `every_ms` apart: a running process's view of its host's clock as it changes.
int PrintOffsets(int samples, int count, double every_ms) {
  for (int i = 0; i < count; ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(every_ms));
    std::cout << Offset(samples) << std::endl;
  }
  return kExitOk;
}

// "2026-12-24T07:01:02.345", local time: the lab's events.log stamp (netlab.sh's stamp()).
std::string Stamp() {
  const std::int64_t ns = Now(CLOCK_REALTIME);
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  localtime_r(&s, &tm);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03d", date, static_cast<int>(ns / 1000000 % 1000));
  return out;
}

void WriteAtomically(const std::string& file, const std::string& content) {
  const std::string temp = file + ".tmp";
  {
    std::ofstream out(temp, std::ios::trunc);
    out << content << "\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temp);
  }
  if (std::rename(temp.c_str(), file.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + temp + " to " + file + ": " + std::strerror(errno));
  }
}

std::string Ms(double ms) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%+.3f", ms);
  return buffer;
}

std::string Number(double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

struct StageOptions {
  std::string file;
  fdi::lab::ClockFault fault;
  std::int64_t since_unix_ns = 0;
  double period_ms = 100;
  std::string events;
  std::string host;
};

int RunStage(const StageOptions& o) {
  const auto elapsed_s = [&] {
    return static_cast<double>(Now(CLOCK_REALTIME) - o.since_unix_ns) * 1e-9;
  };
  bool stepped = fdi::lab::StepDone(o.fault, elapsed_s());
  for (;;) {
    const double t = elapsed_s();
    // The drift as it will be half a period on: the file is then within ± half a period's
    // drift of the true offset until the next write.
    const double ahead_ms = o.fault.drift_ppm * 1e-3 * o.period_ms * 0.5e-3;
    WriteAtomically(o.file, fdi::lab::FaketimeSpec(fdi::lab::OffsetMsAt(o.fault, t) + ahead_ms));
    if (!stepped && fdi::lab::StepDone(o.fault, t)) {
      stepped = true;
      const std::string line = Stamp() + " clock: " + o.host + " step " + Ms(o.fault.step_ms) +
                               " ms at " + Number(o.fault.step_at_s) + " s (offset now " +
                               Ms(fdi::lab::OffsetMsAt(o.fault, t)) + " ms)";
      std::cout << "netlab: " << line << std::endl;
      if (!o.events.empty()) std::ofstream(o.events, std::ios::app) << line << "\n";
    }
    const bool steps_left = o.fault.step_at_s >= 0 && !stepped;
    if (o.fault.drift_ppm == 0 && !steps_left) return kExitOk;
    // The next write: one period on, or the step's moment if that comes first.
    double wait_s = o.period_ms * 1e-3;
    if (steps_left) wait_s = std::min(wait_s, std::max(0.0, o.fault.step_at_s - elapsed_s()));
    std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"netlab_clock: the clock faults of deploy/netlab.sh's emulated hosts"};
  app.require_subcommand(1);
  int samples = 9;
  CLI::App* offset =
      app.add_subcommand("offset", "print CLOCK_REALTIME - CLOCK_MONOTONIC [ns] of this process");
  offset->add_option("--samples", samples, "samples, the tightest one printed")
      ->check(CLI::Range(1, 100000));
  int count = 1;
  double every_ms = 100;
  offset->add_option("--count", count, "lines to print (one offset each)")
      ->check(CLI::Range(1, 1000000));
  offset->add_option("--every-ms", every_ms, "time between the lines [ms]")
      ->check(CLI::Range(0.0, 3600000.0));

  StageOptions o;
  CLI::App* stage =
      app.add_subcommand("stage", "write libfaketime's offset file of a host while it changes");
  stage->add_option("--file", o.file, "libfaketime's FAKETIME_TIMESTAMP_FILE")->required();
  stage->add_option("--offset-ms", o.fault.offset_ms, "offset when set [ms]")->required();
  stage->add_option("--drift-ppm", o.fault.drift_ppm, "drift [ppm]");
  auto* step = stage->add_option("--step-ms", o.fault.step_ms, "a step [ms]");
  auto* at = stage->add_option("--step-at-s", o.fault.step_at_s, "when the step comes [s]")
                 ->check(CLI::NonNegativeNumber);
  step->needs(at);
  at->needs(step);
  stage->add_option("--since-unix-ns", o.since_unix_ns, "when the fault was set [Unix ns]")
      ->required();
  stage->add_option("--period-ms", o.period_ms, "time between writes under a drift [ms]")
      ->check(CLI::Range(1.0, 60000.0));
  stage->add_option("--events", o.events, "the lab's events.log, for the step");
  stage->add_option("--host", o.host, "the host's name, for the step's event");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadUsage;
  }
  try {
    if (*offset) return PrintOffsets(samples, count, every_ms);
    return RunStage(o);
  } catch (const std::exception& e) {
    std::cerr << "netlab_clock: " << e.what() << "\n";
    return kExitFailure;
  }
}
