// Replaying the CSV that `fdi simulate` writes gives exactly the events of running the
// scenario: the log keeps every reading the monitor uses, bit for bit.
#include <gtest/gtest.h>

#include <fstream>

#include "fdi/common/error.hpp"
#include "fdi/io/run_csv_reader.hpp"
#include "fdi/io/run_csv_writer.hpp"
#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

TEST(Replay, RecordedLogGivesTheSameEventsAsTheScenario) {
  const scenario::Scenario sc = PaperScenario("paper_c");
  const std::string path = ::testing::TempDir() + "/replay_paper_c.csv";
  std::vector<FdiEvent> live;
  {
    sim::PlatoonSimulator simulator(sc.sim);
    pipeline::FdiPipeline fdi(OptionsFor(sc.sim));
    io::RunCsvWriter writer(path);
    pipeline::MonitorFrame frame;
    while (!simulator.done()) {
      const sim::Frame& f = simulator.Step();
      writer.Write(f);
      pipeline::ToMonitorFrame(f, &frame);
      fdi.Step(frame, &live);
    }
    writer.Close();
  }
  std::vector<FdiEvent> replayed;
  io::RunCsvReader reader(path);
  pipeline::FdiPipeline fdi(OptionsFor(sc.sim));
  pipeline::MonitorFrame frame;
  int frames = 0;
  while (reader.Next(&frame)) {
    fdi.Step(frame, &replayed);
    ++frames;
  }
  EXPECT_EQ(frames, 10000);
  EXPECT_EQ(reader.vehicles(), 3);
  ASSERT_EQ(Diagnoses(live).size(), 2u);
  EXPECT_EQ(Describe(replayed), Describe(live));
}

TEST(Replay, MalformedLogsAreRefusedWithFileAndLine) {
  const std::string path = ::testing::TempDir() + "/replay_bad.csv";
  std::ofstream(path) << io::RunCsvWriter::Header() << "\n0,0,0,1,2,3\n";
  pipeline::MonitorFrame frame;
  try {
    io::RunCsvReader reader(path);  // reads ahead: the first row is parsed here
    reader.Next(&frame);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: the row has 6 fields"), std::string::npos)
        << e.what();
  }
  // A tick repeated after another one (rows out of order).
  {
    std::ofstream out(path);
    out << io::RunCsvWriter::Header() << "\n";
    const std::string rest(21, ',');
    out << "1,0.01,0" << rest << "\n"
        << "0,0,0" << rest << "\n";
  }
  try {
    io::RunCsvReader reader(path);
    reader.Next(&frame);
    reader.Next(&frame);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: tick 0 does not follow tick 1"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "tick,t_s\n0,0\n";
  try {
    io::RunCsvReader bad_header(path);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'vehicle'"), std::string::npos) << e.what();
  }
}

// A tick or vehicle beyond what an integer holds (the inputs kept in
// tests/fuzz/corpus/run_csv_fuzzer/tick_1e300 and vehicle_1e10) was converted anyway: undefined
// behaviour (UBSan: "1e+300 is outside the range of representable values of type 'long'").
// Now refused like any malformed field, naming the file, line and column.
TEST(Replay, TicksAndVehiclesOutsideTheirRangeAreRefused) {
  const std::string corpus = std::string(FDI_SOURCE_DIR) + "/tests/fuzz/corpus/run_csv_fuzzer/";
  const std::pair<const char*, const char*> cases[] = {
      {"tick_1e300", ":2: column 'tick' holds '1e300', not a whole number in [0, 2^53]"},
      {"vehicle_1e10", ":2: column 'vehicle' holds '1e10', not a whole number in [0, 10000)"}};
  for (const auto& [file, message] : cases) {
    try {
      io::RunCsvReader reader(corpus + file);
      pipeline::MonitorFrame frame;
      reader.Next(&frame);
      ADD_FAILURE() << file << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(corpus + file + message), std::string::npos) << e.what();
    }
  }
  const std::string path = ::testing::TempDir() + "/replay_fraction.csv";
  std::ofstream(path) << io::RunCsvWriter::Header() << "\n0.5,0,0" << std::string(21, ',') << "\n";
  EXPECT_THROW(io::RunCsvReader{path}, InputError);
}

// The seed of tests/fuzz/run_csv_fuzzer that found its first defect: one tick of three vehicles
// written by `fdi simulate`, replayed as `fdi diagnose --log` does (DESIGN §7's parameters for
// the log's vehicle count). Building the pipeline's bank took an empty block past a null
// pointer (geometric::Complement of the whole space): undefined behaviour that UBSan reports,
// so this test fails under deploy/test_sanitized.sh without the fix.
TEST(Replay, AOneTickLogRunsThroughThePipeline) {
  io::RunCsvReader reader(std::string(FDI_SOURCE_DIR) +
                          "/tests/fuzz/corpus/run_csv_fuzzer/simulate_one_tick");
  pipeline::MonitorFrame frame;
  ASSERT_TRUE(reader.Next(&frame));
  EXPECT_EQ(reader.vehicles(), 3);
  pipeline::PipelineOptions options;
  options.platoon = model::PlatoonParams::Uniform(reader.vehicles());
  pipeline::FdiPipeline fdi(options);
  std::vector<FdiEvent> events;
  fdi.Step(frame, &events);
  EXPECT_FALSE(reader.Next(&frame));
}

}  // namespace
}  // namespace fdi::testing
