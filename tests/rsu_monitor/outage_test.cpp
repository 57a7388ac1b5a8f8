// The FDI across outages (docs/ROBUSTNESS.md, "Outages"): paper C as the monitor sees it when
// nothing reaches it for a while — the frames of the gap released without samples (GapBridge
// holds each vehicle's last sample 0.2 s, then its readings are NaN), the events beside an
// absent vehicle not published (the monitor's AlarmPublisher) — with the fault's onset 0–2 s
// before or inside an outage of 0.2–5 s: both faults are diagnosed once the data is back, and
// nothing false is diagnosed because of the gap.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alarm_publisher.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "frame_assembler.hpp"
#include "gap_bridge.hpp"

namespace fdi::services {
namespace {

using decision::FdiEvent;

struct Outage {
  double from_s;
  double length_s;
  bool covers(double t) const { return t >= from_s && t < from_s + length_s; }
};

struct Published {
  std::vector<msg::Alarm> alarms;  ///< What the monitor publishes.
  std::vector<msg::Alarm> diagnoses;
};

// A paper scenario (seed `seed`, to `duration_s`) through the monitor's GapBridge and
// AlarmPublisher, with every vehicle's data missing during `outages`. The monitor's default
// bridge: 20 ticks (0.2 s).
Published RunWithOutages(const std::vector<Outage>& outages, int seed = 1,
                         const std::string& scenario = "paper_c", double duration_s = 80.0) {
  scenario::Scenario sc = scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) +
                                                     "/deploy/scenarios/" + scenario + ".yaml");
  sc.sim.seed = seed;
  sc.sim.duration_s = duration_s;
  sim::PlatoonSimulator simulator(sc.sim);
  pipeline::FdiPipeline fdi(pipeline::OptionsFor(sc.sim, {}, decision::DetectorKind::kAdaptive));
  const int n = sc.sim.platoon.vehicles();
  GapBridge bridge(n, 20);
  pipeline::MonitorFrame frame;
  std::vector<FdiEvent> events;
  Published out;
  AlarmPublisher publisher(0, "outage", [&](msg::Alarm& a) {
    out.alarms.push_back(a);
    if (a.event() == msg::EVENT_DIAGNOSIS || a.event() == msg::EVENT_DIAGNOSIS_CORRECTED) {
      out.diagnoses.push_back(a);
    }
  });
  const auto absent = [&](int v) { return v >= 0 && v < n && bridge.absent(v); };
  while (!simulator.done()) {
    const sim::Frame& s = simulator.Step();
    bool gone = false;
    for (const Outage& o : outages) gone = gone || o.covers(s.t_s);
    PendingFrame p;
    p.tick = s.tick;
    p.samples = s.samples;
    p.have.assign(n, gone ? 0 : 1);
    p.have_truth = p.have;
    p.nothing_arrived = gone;
    FillSamples(p, sc.sim.period_s, &frame);
    frame.roadside_gap_m = s.roadside_gap_m;
    if (gone) frame.roadside_gap_m.assign(n - 1, std::nan(""));
    bridge.Bridge(p, RoadsidePiece::kVehicleTruth, &frame);
    events.clear();
    fdi.Step(frame, &events);
    for (const FdiEvent& e : events) publisher.PublishEvent(e, absent, 0);
    publisher.PublishDeferred(absent, 0);
  }
  return out;
}

std::string Describe(const std::vector<msg::Alarm>& alarms) {
  std::string s;
  for (const msg::Alarm& a : alarms) s += a.alarm_id() + ": " + a.message() + "\n";
  return s;
}

// Paper C's two faults: follower 1's front IR from 28 s, follower 2's right encoder from 53 s.
void ExpectPaperC(const Published& p, const std::string& what) {
  ASSERT_EQ(p.diagnoses.size(), 2u) << what << "\n" << Describe(p.alarms);
  EXPECT_EQ(p.diagnoses[0].alarm_id(), "p0/diagnosis/v1/ir_front") << what;
  EXPECT_EQ(p.diagnoses[1].alarm_id(), "p0/diagnosis/v2/encoder_right") << what << "\n"
                                                                        << Describe(p.alarms);
}

TEST(Outage, NoOutageGivesPaperC) { ExpectPaperC(RunWithOutages({}), "no outage"); }

// Fades of `length_s` every `every_s` from `from_s` to `to_s`.
std::vector<Outage> Fades(double length_s, double every_s, double from_s, double to_s) {
  std::vector<Outage> out;
  for (double t = from_s; t < to_s; t += every_s) out.push_back({t, length_s});
  return out;
}

// The lab's fade trains of real radios (1 s every 5 s; 0.3 s every 1.5 s; 0.5 s every 3 s),
// over the whole run after the warm-up, in three seeds: both faults, nothing else.
TEST(Outage, FadeTrainsGivePaperCInEverySeed) {
  for (int seed = 1; seed <= 3; ++seed) {
    for (auto [length, every] : {std::pair{1.0, 5.0}, {0.3, 1.5}, {0.5, 3.0}}) {
      for (double phase : {0.0, 0.4, 0.8}) {
        const Published p = RunWithOutages(Fades(length, every, 12.0 + phase * every, 80.0), seed);
        ExpectPaperC(p, "seed " + std::to_string(seed) + ", fades of " + std::to_string(length) +
                            " s every " + std::to_string(every) + " s, phase " +
                            std::to_string(phase));
      }
    }
  }
}

// Fault-free paper A (the leader's speed dip at 67–71 s) under outages of 0.2–5 s, one at a
// time across the run and the dip, and under the fade trains: no diagnosis.
TEST(Outage, NothingFalseIsDiagnosedBecauseOfAGap) {
  for (double length : {0.2, 0.5, 1.0, 2.0, 5.0}) {
    for (double from : {15.0, 40.0, 66.0, 68.0, 70.5}) {
      const Published p = RunWithOutages({{from, length}}, 1, "paper_a", 85.0);
      EXPECT_TRUE(p.diagnoses.empty()) << "outage of " << length << " s from " << from << " s\n"
                                       << Describe(p.alarms);
    }
  }
  for (auto [length, every] : {std::pair{1.0, 5.0}, {0.3, 1.5}, {2.0, 6.0}}) {
    const Published p = RunWithOutages(Fades(length, every, 12.0, 85.0), 2, "paper_a", 85.0);
    EXPECT_TRUE(p.diagnoses.empty()) << "fades of " << length << " s every " << every << " s\n"
                                     << Describe(p.alarms);
  }
}

class OutageAroundAnOnset : public ::testing::TestWithParam<std::tuple<double, double>> {};

// (outage start − onset, outage length): from 2 s after the onset to the onset half-way into
// the outage.
TEST_P(OutageAroundAnOnset, BothFaultsAreDiagnosedOnceTheDataIsBack) {
  const auto [after_onset_s, length_s] = GetParam();
  for (double onset : {28.0, 53.0}) {
    const double from = onset + (after_onset_s < 0.0 ? -0.5 * length_s : after_onset_s);
    const Published p = RunWithOutages({{from, length_s}});
    ExpectPaperC(p, "outage of " + std::to_string(length_s) + " s from " + std::to_string(from) +
                        " s (onset " + std::to_string(onset) + " s)");
  }
}

// −1: the onset half-way into the outage.
INSTANTIATE_TEST_SUITE_P(StartsAndLengths, OutageAroundAnOnset,
                         ::testing::Combine(::testing::Values(2.0, 1.0, 0.5, 0.2, 0.0, -1.0),
                                            ::testing::Values(0.2, 0.5, 1.0, 2.0, 5.0)));

}  // namespace
}  // namespace fdi::services
