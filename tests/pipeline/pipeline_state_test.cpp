// SavePipelineState / RestorePipelineState, the RSU handover: a pipeline restored from the state
// of another one, cut anywhere (in the warm-up, right after it, with an isolation pending, after a
// diagnosis, during refused data and an outage), steps on bit for bit as the one never cut — its
// events, every field, its snapshot after every frame and its own state at every later cut. A
// state of other options, truncated, random or corrupted bytes are refused with a message and
// change nothing; bytes of broken structure behind a matching checksum are refused or restored,
// never a crash.
#include "fdi/pipeline/pipeline_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

using decision::DetectorKind;
using pipeline::FdiPipeline;
using pipeline::MonitorFrame;
using pipeline::PipelineOptions;
using pipeline::PipelineSnapshot;
using Tamper = std::function<void(MonitorFrame*)>;

const char kManoeuvres[] = "/deploy/campaigns/bases/manoeuvres.yaml";

scenario::Scenario Manoeuvres(int vehicles, std::uint64_t seed) {
  scenario::ScenarioOverrides o;
  o.vehicles = vehicles;
  o.seed = seed;
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + kManoeuvres, o);
}

std::vector<MonitorFrame> Frames(const sim::SimulationConfig& c, const Tamper& tamper = {}) {
  sim::PlatoonSimulator simulator(c);
  std::vector<MonitorFrame> frames;
  while (!simulator.done()) {
    frames.push_back(pipeline::ToMonitorFrame(simulator.Step()));
    if (tamper) tamper(&frames.back());
  }
  return frames;
}

// Bit for bit: NaN equals the same NaN, −0 differs from +0.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string Bits(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// The first field in which two events differ ("" if none).
std::string EventDifference(const FdiEvent& a, const FdiEvent& b) {
  auto number = [](const char* name, double x, double y) {
    return SameBits(x, y) ? std::string() : std::string(name) + " " + Bits(x) + " vs " + Bits(y);
  };
  auto text = [](const char* name, const std::string& x, const std::string& y) {
    return x == y ? std::string() : std::string(name) + " '" + x + "' vs '" + y + "'";
  };
  for (const std::string& d :
       {number("t_s", a.t_s, b.t_s), number("value", a.value, b.value),
        number("threshold", a.threshold, b.threshold), number("onset_s", a.onset_s, b.onset_s),
        text("residual", a.residual, b.residual), text("component", a.component, b.component),
        text("reason", a.reason, b.reason),
        text("corrects_component", a.corrects_component, b.corrects_component),
        text("message", a.message, b.message)}) {
    if (!d.empty()) return d;
  }
  if (a.type != b.type || a.level != b.level) return "type or level";
  if (a.spacing != b.spacing || a.vehicle != b.vehicle || a.corrects_vehicle != b.corrects_vehicle)
    return "spacing, vehicle or corrects_vehicle";
  if (a.candidates != b.candidates) return "candidates";
  return "";
}

std::string VectorDifference(const char* name, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return std::string(name) + " size";
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!SameBits(a(i), b(i))) {
      return std::string(name) + "(" + std::to_string(i) + ") " + Bits(a(i)) + " vs " + Bits(b(i));
    }
  }
  return "";
}

// The first field in which two snapshots differ ("" if none).
std::string SnapshotDifference(const PipelineSnapshot& a, const PipelineSnapshot& b) {
  if (!SameBits(a.t_s, b.t_s)) return "t_s";
  if (!SameBits(a.first_t_s, b.first_t_s)) return "first_t_s";
  if (a.warm != b.warm) return "warm";
  if (!SameBits(a.desired_gap_m, b.desired_gap_m)) return "desired_gap_m";
  for (const std::string& d : {VectorDifference("spacing_m", a.spacing_m, b.spacing_m),
                               VectorDifference("residual", a.residual, b.residual),
                               VectorDifference("statistic", a.statistic, b.statistic),
                               VectorDifference("threshold", a.threshold, b.threshold)}) {
    if (!d.empty()) return d;
  }
  if (a.system_alarm != b.system_alarm) return "system_alarm";
  if (a.component_flags != b.component_flags) return "component_flags";
  if (a.component_ratio.size() != b.component_ratio.size()) return "component_ratio size";
  for (size_t i = 0; i < a.component_ratio.size(); ++i) {
    for (size_t r = 0; r < a.component_ratio[i].size(); ++r) {
      if (!SameBits(a.component_ratio[i][r], b.component_ratio[i][r])) {
        return "component_ratio[" + std::to_string(i) + "][" + std::to_string(r) + "]";
      }
    }
  }
  return "";
}

// What a pipeline did at each frame: its events and its snapshot after it; and its saved state
// after some numbers of frames.
struct Record {
  std::vector<std::vector<FdiEvent>> events;
  std::vector<PipelineSnapshot> snapshots;
  std::map<size_t, std::string> states;
};

Record Recorded(const PipelineOptions& o, const std::vector<MonitorFrame>& frames) {
  FdiPipeline fdi(o);
  Record r;
  for (const MonitorFrame& f : frames) {
    r.events.emplace_back();
    fdi.Step(f, &r.events.back());
    r.snapshots.push_back(fdi.snapshot());
  }
  return r;
}

// Steps `fdi` through frames [from, end) and compares each frame's events and snapshot with the
// reference's, and its saved state with the reference's where it has one (a member left out of
// a SerializeState that changes no event or snapshot still changes a member that is in it):
// "" if all equal, else the first difference.
std::string Replay(FdiPipeline* fdi, const std::vector<MonitorFrame>& frames, size_t from,
                   const Record& reference) {
  std::vector<FdiEvent> events;
  for (size_t k = from; k < frames.size(); ++k) {
    events.clear();
    fdi->Step(frames[k], &events);
    const std::string at = "frame " + std::to_string(k) + " (t = " + Bits(frames[k].t_s) + " s): ";
    const auto& want = reference.events[k];
    if (events.size() != want.size()) {
      return at + std::to_string(events.size()) + " events instead of " +
             std::to_string(want.size()) + "\ngot:\n" + Describe(events) + "wanted:\n" +
             Describe(want);
    }
    for (size_t e = 0; e < events.size(); ++e) {
      const std::string d = EventDifference(events[e], want[e]);
      if (!d.empty()) return at + "event " + std::to_string(e) + ": " + d;
    }
    const std::string d = SnapshotDifference(fdi->snapshot(), reference.snapshots[k]);
    if (!d.empty()) return at + "snapshot " + d;
    const auto state = reference.states.find(k + 1);
    if (state != reference.states.end()) {
      const std::string mine = pipeline::SavePipelineState(*fdi);
      if (mine != state->second) {
        size_t byte = 0;
        while (byte < mine.size() && byte < state->second.size() &&
               mine[byte] == state->second[byte])
          ++byte;
        return at + "its state (" + std::to_string(mine.size()) + " bytes) differs from the " +
               "reference's (" + std::to_string(state->second.size()) + ") from byte " +
               std::to_string(byte);
      }
    }
  }
  return "";
}

size_t FrameAt(const std::vector<MonitorFrame>& frames, double t_s) {
  size_t k = 0;
  while (k < frames.size() && frames[k].t_s + 1e-9 < t_s) ++k;
  return k;
}

// A cut: the state saved after `frames` frames.
struct Cut {
  size_t frames;
  std::string why;
};

// The cuts of DESIGN §4–§6's phases in the reference run — the warm-up, right after it, right
// after each of the first system alarms (an isolation pending until its diagnosis) and component
// flags, around each of the first diagnoses — then `extra_s` and seeded random ones.
std::vector<Cut> CutsOf(const Record& r, const std::vector<MonitorFrame>& frames,
                        const std::vector<double>& extra_s) {
  constexpr int kEach = 3;  // cuts around the first three of each kind of event
  std::vector<Cut> cuts = {{0, "before the first frame"},
                           {FrameAt(frames, 1.0), "in the warm-up"},
                           {FrameAt(frames, 3.0), "in the warm-up, learning the noise (GLR)"}};
  size_t warm = 0;
  int system_alarms = 0, component_alarms = 0, diagnoses = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (warm == 0 && r.snapshots[k].warm) {
      warm = k + 1;
      cuts.push_back({warm, "right after the warm-up"});
    }
    for (const FdiEvent& e : r.events[k]) {
      const bool raised = e.type == EventType::kAlarmRaised;
      if (raised && e.level == EventLevel::kSystem && system_alarms++ < kEach) {
        cuts.push_back({k + 1, "right after system alarm " + e.residual + " at " + Bits(e.t_s)});
      }
      if (raised && e.level == EventLevel::kComponent && component_alarms++ < kEach) {
        cuts.push_back({k + 1, "right after component flag " + e.residual + " at " + Bits(e.t_s)});
      }
      if (decision::IsDiagnosis(e.type) && diagnoses++ < kEach) {
        cuts.push_back({k, "right before the diagnosis at " + Bits(e.t_s)});
        cuts.push_back({k + 1, "right after the diagnosis at " + Bits(e.t_s)});
      }
    }
  }
  EXPECT_GT(warm, 0u);
  EXPECT_GT(diagnoses, 0) << "the scenario gives no diagnosis to cut around";
  for (double t : extra_s) cuts.push_back({FrameAt(frames, t), "at " + Bits(t) + " s"});
  std::mt19937 random(17);
  std::uniform_int_distribution<size_t> anywhere(1, frames.size() - 1);
  for (int k = 0; k < 3; ++k) cuts.push_back({anywhere(random), "at a random frame"});
  cuts.push_back({frames.size() - 1, "before the last frame"});
  std::sort(cuts.begin(), cuts.end(),
            [](const Cut& a, const Cut& b) { return a.frames < b.frames; });
  return cuts;
}

struct HandoverCase {
  std::string name;
  std::function<scenario::Scenario()> scenario;
  DetectorKind detector;
  Tamper tamper;
  std::vector<double> extra_cuts_s;
};

class Handover : public ::testing::TestWithParam<HandoverCase> {};

TEST_P(Handover, TheRestoredPipelineStepsOnBitForBit) {
  const HandoverCase& c = GetParam();
  const scenario::Scenario sc = c.scenario();
  const PipelineOptions o = pipeline::OptionsFor(sc, c.detector);
  const std::vector<MonitorFrame> frames = Frames(sc.sim, c.tamper);
  // A: the run never cut.
  Record a = Recorded(o, frames);
  const std::vector<Cut> cuts = CutsOf(a, frames, c.extra_cuts_s);

  // B runs from the start and saves its state at every cut; saving changes nothing of its run.
  FdiPipeline b(o);
  std::vector<std::string> states;
  size_t next = 0;
  for (const Cut& cut : cuts) {
    for (; next < cut.frames; ++next) {
      std::vector<FdiEvent> events;
      b.Step(frames[next], &events);
    }
    states.push_back(pipeline::SavePipelineState(b));
  }
  ASSERT_EQ(Replay(&b, frames, next, a), "") << "B after its last save";
  // B's states are the reference's: every C below must have them at the later cuts and the end.
  for (size_t k = 0; k < cuts.size(); ++k) a.states[cuts[k].frames] = states[k];
  a.states[frames.size()] = pipeline::SavePipelineState(b);

  // C, built from the same options, restores B's state at the cut and steps on as A did.
  for (size_t k = 0; k < cuts.size(); ++k) {
    SCOPED_TRACE("cut after " + std::to_string(cuts[k].frames) + " frames: " + cuts[k].why);
    FdiPipeline fdi(o);
    ASSERT_NO_THROW(pipeline::RestorePipelineState(states[k], &fdi));
    if (cuts[k].frames > 0) {
      EXPECT_EQ(SnapshotDifference(fdi.snapshot(), a.snapshots[cuts[k].frames - 1]), "");
    }
    EXPECT_EQ(pipeline::SavePipelineState(fdi), states[k]) << "a restored state saves the same";
    EXPECT_EQ(Replay(&fdi, frames, cuts[k].frames, a), "");
  }
}

void Absent(sim::SensorSample* s) {
  s->ir_front_m = s->ir_rear_m = s->wheel_left_rad_s = s->wheel_right_rad_s = s->gyro_rad_s =
      s->accel_m_s2 = s->gps_lat_deg = s->gps_lon_deg = NAN;
  s->gps_fresh = false;
}

// Invalid data and outages on paper C: vehicle 1's left encoder gives NaN for 3 s (a data
// diagnosis), spacing d0 is refused for 0.5 s, vehicle 1's accelerometer for 0.3 s at the IR
// fault's onset (its channel's decisions withheld, the alarm raised after the hold), vehicle 2
// is absent for 0.6 s (the evidence clock stops) and for 12 s (it runs again after 10 s), and
// its gyro is stuck for 1 s.
void TamperPaperC(MonitorFrame* f) {
  const double t = f->t_s;
  if (t >= 20.0 && t < 23.0) f->samples[1].wheel_left_rad_s = NAN;
  if (t >= 25.0 && t < 25.5) f->roadside_gap_m[0] = NAN;
  if (t >= 28.5 && t < 28.8) f->samples[1].accel_m_s2 = NAN;
  if ((t >= 30.0 && t < 30.6) || (t >= 60.0 && t < 72.0)) Absent(&f->samples[2]);
  if (t >= 35.0 && t < 36.0) f->samples[2].gyro_rad_s = 0.0125;
}

// The manoeuvres' reference speed is not broadcast for 1 s during the sinusoid: the pipeline
// holds the last one.
void TamperReferenceSpeed(MonitorFrame* f) {
  if (f->t_s < 20.0 || f->t_s >= 21.0) return;
  for (sim::SensorSample& s : f->samples) s.v_ref_m_s = NAN;
}

// After the actuator fault's alarm (40.77 s), vehicle 1's gyro is refused for 0.7 s and its GPS
// for 1.3 s: R2 and R5 have empty blocks, and cannot exclude the encoders any more.
void TamperAfterTheActuatorAlarm(MonitorFrame* f) {
  const double t = f->t_s;
  if (t >= 40.9 && t < 41.6) f->samples[1].gyro_rad_s = NAN;
  if (t >= 40.9 && t < 42.2) f->samples[1].gps_lat_deg = f->samples[1].gps_lon_deg = NAN;
}

scenario::Scenario WithFault(scenario::Scenario sc, int vehicle, sim::Component component,
                             sim::FaultKind kind, double value, double start_s, double end_s) {
  sim::FaultSpec f;
  f.vehicle = vehicle;
  f.component = component;
  f.kind = kind;
  f.value = value;
  f.start_s = start_s;
  sc.sim.faults = {f};
  sc.sim.duration_s = end_s;
  return sc;
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, Handover,
    ::testing::Values(
        // Two faults one after the other: an IR bias (system alarm, then its signature), an
        // encoder's gain (R2, R3, R5).
        HandoverCase{
            "paper_c", [] { return PaperScenario("paper_c"); }, DetectorKind::kAdaptive, {}, {}},
        // A 5 % encoder gain on follower 1 of five in the manoeuvres: no signature, told apart
        // from the gyro by the likelihood test's block means.
        HandoverCase{"manoeuvres_encoder_gain",
                     [] {
                       return WithFault(Manoeuvres(5, 1), 1, sim::Component::kEncoderRight,
                                        sim::FaultKind::kGain, 0.95, 35.0, 45.0);
                     },
                     DetectorKind::kAdaptive,
                     TamperReferenceSpeed,
                     {20.5, 35.5, 37.0}},
        // A 2 cm IR bias on follower 2 of three, the lag-compensated threshold.
        HandoverCase{"manoeuvres_ir_bias_lag_compensated",
                     [] {
                       return WithFault(Manoeuvres(3, 2), 2, sim::Component::kIrFront,
                                        sim::FaultKind::kBias, -0.02, 50.0, 60.0);
                     },
                     DetectorKind::kLagCompensated,
                     {},
                     {20.0, 50.5}},
        // The GLR (its ring and the noise it learns) and the CUSUM on paper B's IR bias.
        HandoverCase{
            "paper_b_glr", [] { return PaperScenario("paper_b"); }, DetectorKind::kGlr, {}, {}},
        HandoverCase{
            "paper_b_cusum", [] { return PaperScenario("paper_b"); }, DetectorKind::kCusum, {}, {}},
        // An actuator fault: the sensor exclusion's conclusion, "actuator", and with the blocks
        // of R2 and R5 empty after the alarm, "undetermined".
        HandoverCase{"actuator_follower",
                     [] { return PaperScenario("actuator_follower"); },
                     DetectorKind::kAdaptive,
                     {},
                     {40.5, 42.0}},
        HandoverCase{"actuator_follower_gaps",
                     [] { return PaperScenario("actuator_follower"); },
                     DetectorKind::kAdaptive,
                     TamperAfterTheActuatorAlarm,
                     {41.7, 42.3}},
        // Refused data, a data diagnosis, withheld decisions and an outage.
        HandoverCase{"paper_c_invalid_data",
                     [] { return PaperScenario("paper_c"); },
                     DetectorKind::kAdaptive,
                     TamperPaperC,
                     {20.5, 21.5, 25.2, 25.8, 28.7, 29.5, 30.3, 30.9, 35.5, 65.0, 71.0}}),
    [](const ::testing::TestParamInfo<HandoverCase>& info) { return info.param.name; });

// A pipeline of paper C and its frames, stepped to `t_s`.
struct Stepped {
  PipelineOptions options;
  std::vector<MonitorFrame> frames;
  size_t at = 0;
};

Stepped PaperC(double t_s, DetectorKind detector = DetectorKind::kAdaptive) {
  const scenario::Scenario sc = PaperScenario("paper_c");
  Stepped s{pipeline::OptionsFor(sc, detector), Frames(sc.sim), 0};
  s.at = FrameAt(s.frames, t_s);
  return s;
}

void StepTo(FdiPipeline* fdi, const std::vector<MonitorFrame>& frames, size_t from, size_t to) {
  std::vector<FdiEvent> events;
  for (size_t k = from; k < to; ++k) fdi->Step(frames[k], &events);
}

std::string StateAt(const Stepped& s) {
  FdiPipeline fdi(s.options);
  StepTo(&fdi, s.frames, 0, s.at);
  return pipeline::SavePipelineState(fdi);
}

// Expects RestorePipelineState(bytes) into `fdi` to throw InvalidArgument whose message contains
// `needle`, and `fdi` to be unchanged: its state saves the same bytes as before.
void ExpectRefused(const std::string& bytes, FdiPipeline* fdi, const std::string& needle) {
  const std::string before = pipeline::SavePipelineState(*fdi);
  try {
    pipeline::RestorePipelineState(bytes, fdi);
    ADD_FAILURE() << "restored " << bytes.size() << " bytes; expected a refusal with '" << needle
                  << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  EXPECT_TRUE(pipeline::SavePipelineState(*fdi) == before) << "a refused restore changed it";
}

TEST(PipelineState, AStateOfOtherOptionsIsRefusedNamingWhatDiffers) {
  const std::string state = StateAt(PaperC(30.0));
  {
    // Another vehicle count, and with it the channels.
    sim::SimulationConfig five;
    five.platoon = model::PlatoonParams::Uniform(5);
    five.duration_s = 12.0;
    const std::vector<MonitorFrame> frames = Frames(five);
    FdiPipeline fdi(OptionsFor(five)), twin(OptionsFor(five));
    StepTo(&fdi, frames, 0, 600);
    StepTo(&twin, frames, 0, 600);
    ExpectRefused(state, &fdi, "vehicles 3 (this pipeline: 5)");
    ExpectRefused(state, &fdi, "channel vehicles 1, 2 (this pipeline: 1, 2, 3, 4)");
    // Still usable, and on as its twin that never saw the state.
    const Record twin_rest = [&] {
      Record r;
      r.events.resize(frames.size());
      r.snapshots.resize(frames.size());
      for (size_t k = 600; k < frames.size(); ++k) {
        twin.Step(frames[k], &r.events[k]);
        r.snapshots[k] = twin.snapshot();
      }
      return r;
    }();
    EXPECT_EQ(Replay(&fdi, frames, 600, twin_rest), "");
  }
  {
    // Another detector.
    Stepped lag = PaperC(30.0, DetectorKind::kLagCompensated);
    FdiPipeline fdi(lag.options);
    StepTo(&fdi, lag.frames, 0, 1000);
    ExpectRefused(state, &fdi, "detector adaptive (this pipeline: lag_compensated)");
  }
  {
    // Another component threshold, and another period (with everything it derives).
    Stepped other = PaperC(30.0);
    other.options.fdi.ir_threshold_m = 0.04;
    FdiPipeline fdi(other.options);
    ExpectRefused(state, &fdi, "fdi.component.ir_m 0.029999999999999999 (this pipeline: 0.04");
    other.options = PaperC(0.0).options;
    other.options.period_s = 0.02;
    FdiPipeline slower(other.options);
    ExpectRefused(state, &slower, "period_s 0.01 (this pipeline: 0.02)");
  }
}

// The header's length and checksum (pipeline_state.hpp) recomputed for `bytes`: what the
// archive's own checks see of a state cut or changed past the header's.
void Reseal(std::string* bytes) {
  constexpr size_t kHeader = 28;
  auto word = [&](size_t at, size_t n) {
    std::uint64_t w = 0;
    for (size_t k = 0; k < n; ++k)
      w |= std::uint64_t{static_cast<unsigned char>((*bytes)[at + k])} << (8 * k);
    return w;
  };
  const size_t length = bytes->size() - kHeader;
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (size_t k = 0; k < length; k += 8) {
    h = (h ^ word(kHeader + k, std::min<size_t>(8, length - k))) * 0x100000001b3ull;
  }
  for (int k = 0; k < 8; ++k) {
    (*bytes)[12 + k] = static_cast<char>((std::uint64_t{length} >> (8 * k)) & 0xff);
    (*bytes)[20 + k] = static_cast<char>((h >> (8 * k)) & 0xff);
  }
}

TEST(PipelineState, EveryTruncationIsRefusedAndChangesNothing) {
  const Stepped s = PaperC(40.0);  // after the first diagnosis: pendings, flags, rings all used
  const std::string state = StateAt(s);
  FdiPipeline fdi(s.options);
  StepTo(&fdi, s.frames, 0, 700);
  const std::string before = pipeline::SavePipelineState(fdi);
  auto expect_refused = [&](const std::string& bytes, const char* what, size_t n) {
    try {
      pipeline::RestorePipelineState(bytes, &fdi);
      ADD_FAILURE() << what << " of " << n << " of " << state.size() << " bytes was restored";
    } catch (const InvalidArgument& e) {
      const std::string m = e.what();
      if (m.find("truncated") == std::string::npos &&
          m.find("not a pipeline state") == std::string::npos) {
        ADD_FAILURE() << what << " of " << n << ": " << m;
      }
    }
  };
  // Every prefix (the header's length says what is missing).
  std::string prefix;
  for (size_t n = 0; n < state.size(); ++n) {
    prefix.assign(state, 0, n);
    expect_refused(prefix, "a prefix", n);
    if (n % 1009 == 0) {
      ASSERT_TRUE(pipeline::SavePipelineState(fdi) == before) << "prefix " << n;
    }
  }
  // Prefixes with the header made to match: the archive runs out. Every one through the
  // fingerprint, then every 37th, then the last 64.
  std::vector<size_t> lengths;
  for (size_t n = 28; n < std::min<size_t>(state.size(), 4096); ++n) lengths.push_back(n);
  for (size_t n = 4096; n + 64 < state.size(); n += 37) lengths.push_back(n);
  for (size_t n = state.size() - 64; n < state.size(); ++n) lengths.push_back(n);
  for (size_t n : lengths) {
    prefix.assign(state, 0, n);
    Reseal(&prefix);
    expect_refused(prefix, "a resealed prefix", n);
  }
  EXPECT_TRUE(pipeline::SavePipelineState(fdi) == before);
  // One byte more is refused too, and the header's checks say what they found.
  ExpectRefused(state + '\0', &fdi, "1 bytes after the end of the state");
  std::string longer = state + '\0';
  Reseal(&longer);
  ExpectRefused(longer, &fdi, "1 bytes after the end of the state");
  ExpectRefused("", &fdi, "not a pipeline state");
  ExpectRefused(state.substr(0, 10), &fdi, "truncated: 10 bytes, not even its 28-byte header");
  ExpectRefused(state.substr(0, 1000), &fdi,
                "truncated: 972 of its " + std::to_string(state.size() - 28) + " bytes");
  std::string other_version = state;
  other_version[8] = 2;
  ExpectRefused(other_version, &fdi, "format version 2; this build reads version 1");
}

TEST(PipelineState, RandomAndCorruptedBytesAreRefused) {
  const Stepped s = PaperC(40.0);
  const std::string state = StateAt(s);
  FdiPipeline fdi(s.options);
  StepTo(&fdi, s.frames, 0, 700);
  const std::string before = pipeline::SavePipelineState(fdi);
  std::mt19937_64 random(5);
  auto bytes = [&](size_t n) {
    std::string out(n, '\0');
    for (char& ch : out) ch = static_cast<char>(random());
    return out;
  };
  std::uniform_int_distribution<size_t> length(0, 2 * state.size());
  std::uniform_int_distribution<size_t> position(0, state.size() - 1);
  for (int k = 0; k < 200; ++k) {
    // Random bytes; the header and random bytes; a real prefix and random bytes.
    EXPECT_THROW(pipeline::RestorePipelineState(bytes(length(random) % 4096), &fdi),
                 InvalidArgument);
    EXPECT_THROW(pipeline::RestorePipelineState(state.substr(0, 28) + bytes(length(random)), &fdi),
                 InvalidArgument);
    const size_t cut = position(random);
    EXPECT_THROW(
        pipeline::RestorePipelineState(state.substr(0, cut) + bytes(1 + length(random)), &fdi),
        InvalidArgument);
  }
  // One byte changed anywhere: the header's checks or the checksum refuse it.
  for (int k = 0; k < 400; ++k) {
    std::string corrupted = state;
    const size_t at = position(random);
    corrupted[at] = static_cast<char>(corrupted[at] ^ static_cast<char>(1 + random() % 255));
    ExpectRefused(corrupted, &fdi, at >= 28 ? "checksum" : "");
  }
  EXPECT_TRUE(pipeline::SavePipelineState(fdi) == before);
}

TEST(PipelineState, ResealedBytesOfBrokenStructureAreRefusedSafely) {
  // Past the checksum, the archive's own checks: a length, an index, a count or a flag out of
  // range, a missing value, random bytes after a real prefix. Either refused, or (a changed
  // double, a status) restored; never a crash or an access out of bounds (the sanitized build).
  // The pipeline is not stepped on a restored one: a state's values are trusted
  // (pipeline_state.hpp).
  const Stepped s = PaperC(40.0);
  const std::string state = StateAt(s);
  std::mt19937_64 random(7);
  std::uniform_int_distribution<size_t> position(28, state.size() - 1);
  int refused = 0, restored = 0;
  for (int k = 0; k < 600; ++k) {
    std::string changed = state;
    if (k % 3 == 2) {
      changed.resize(position(random));
      for (int b = 0; b < 64; ++b) changed.push_back(static_cast<char>(random()));
    } else {
      const size_t at = position(random);
      changed[at] = static_cast<char>(changed[at] ^ static_cast<char>(1 + random() % 255));
    }
    Reseal(&changed);
    FdiPipeline target(s.options);
    const std::string before = pipeline::SavePipelineState(target);
    try {
      pipeline::RestorePipelineState(changed, &target);
      ++restored;
    } catch (const InvalidArgument&) {
      ++refused;
      ASSERT_TRUE(pipeline::SavePipelineState(target) == before);
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(restored, 0);
}

TEST(PipelineState, RestoringTwiceIntoOnePipelineWorks) {
  const Stepped s = PaperC(0.0);
  const Record a = Recorded(s.options, s.frames);
  FdiPipeline b(s.options);
  const size_t first = FrameAt(s.frames, 20.0), second = FrameAt(s.frames, 45.0);
  StepTo(&b, s.frames, 0, first);
  const std::string at_20 = pipeline::SavePipelineState(b);
  StepTo(&b, s.frames, first, second);
  const std::string at_45 = pipeline::SavePipelineState(b);

  FdiPipeline c(s.options);
  pipeline::RestorePipelineState(at_45, &c);
  StepTo(&c, s.frames, second, second + 100);  // runs on a while
  pipeline::RestorePipelineState(at_20, &c);   // back to 20 s
  EXPECT_EQ(Replay(&c, s.frames, first, a), "");
  pipeline::RestorePipelineState(at_45, &c);
  pipeline::RestorePipelineState(at_45, &c);  // the same state again
  EXPECT_EQ(pipeline::SavePipelineState(c), at_45);
  EXPECT_EQ(Replay(&c, s.frames, second, a), "");
}

TEST(PipelineState, NonFiniteValuesRoundTripBitForBit) {
  // A pipeline that has seen no frame: NaN first_t_s, residuals and evidence times.
  const Stepped s = PaperC(10.0);
  {
    FdiPipeline fresh(s.options), target(s.options);
    StepTo(&target, s.frames, 0, 300);
    pipeline::RestorePipelineState(pipeline::SavePipelineState(fresh), &target);
    EXPECT_TRUE(std::isnan(target.snapshot().first_t_s));
    EXPECT_EQ(SnapshotDifference(target.snapshot(), fresh.snapshot()), "");
    EXPECT_EQ(Replay(&target, s.frames, 0, Recorded(s.options, s.frames)), "");
  }
  // ±inf thresholds: the fixed detector with an infinite threshold scale (θ = ±inf).
  for (double scale :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE("threshold scale " + Bits(scale));
    Stepped fixed = PaperC(10.0, DetectorKind::kFixed);
    fixed.options.threshold_scale = scale;
    const Record a = Recorded(fixed.options, fixed.frames);
    FdiPipeline b(fixed.options), c(fixed.options);
    StepTo(&b, fixed.frames, 0, fixed.at);
    ASSERT_TRUE(SameBits(b.snapshot().threshold(0), scale));
    pipeline::RestorePipelineState(pipeline::SavePipelineState(b), &c);
    EXPECT_TRUE(SameBits(c.snapshot().threshold(0), scale));
    EXPECT_EQ(Replay(&c, fixed.frames, fixed.at, a), "");
  }
}

}  // namespace
}  // namespace fdi::testing
