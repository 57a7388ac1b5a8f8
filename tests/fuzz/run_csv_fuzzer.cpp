// libFuzzer target: a recorded log, as `fdi diagnose --log FILE` reads it
// (libfdi/src/io/run_csv_reader.cpp: fdi::io::RunCsvReader over a file; the input is given to
// it as an in-memory file), and what libfdi/cli/diagnosis_run.cpp does with the frames: the
// period from the first two ticks, the pipeline for the log's vehicle count (small platoons
// only, and at most kMaxFrames frames: the design grows with the vehicles, the time with the
// rows).
//
// A documented refusal (fdi::InvalidArgument: InputError naming the file and line, exit status
// 2) is a normal outcome; anything else that escapes, a crash, a sanitizer report, a hang are
// findings.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fdi/common/error.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/model/platoon_params.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/pipeline/pipeline_options.hpp"
#include "fuzz_support.hpp"

namespace {
constexpr int kMaxVehiclesToRun = 8;
constexpr int kMaxFrames = 200;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fdi::fuzz::MemoryFile file(data, size);
  if (!file.ok()) return 0;
  try {
    fdi::io::RunCsvReader reader(file.path());
    fdi::pipeline::MonitorFrame frame, second;
    if (!reader.Next(&frame)) return 0;  // diagnose: "the log has no rows"
    const int n = reader.vehicles();
    const bool has_second = reader.Next(&second);
    if (n > kMaxVehiclesToRun) {
      while (reader.Next(&frame)) {
      }
      return 0;
    }
    // As diagnosis_run.cpp without a scenario: DESIGN §7's parameters for n vehicles, the
    // period from the first two ticks.
    fdi::pipeline::PipelineOptions options;
    options.platoon = fdi::model::PlatoonParams::Uniform(n);
    if (has_second) options.period_s = (second.t_s - frame.t_s) / double(second.tick - frame.tick);
    fdi::pipeline::FdiPipeline fdi(options);
    std::vector<fdi::decision::FdiEvent> events;
    fdi.Step(frame, &events);
    if (!has_second) return 0;
    fdi.Step(second, &events);
    for (int k = 2; k < kMaxFrames && reader.Next(&frame); ++k) fdi.Step(frame, &events);
  } catch (const fdi::InvalidArgument&) {
    // bad input, refused with a message: exit status 2 in `fdi diagnose`
  }
  return 0;
}
