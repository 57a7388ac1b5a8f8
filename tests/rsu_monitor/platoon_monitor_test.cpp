// PlatoonMonitor through its public API, without DDS (a SampleInfo names the writer, the
// DiscoveredWriters are told of writers as Fast DDS would tell them): each vehicle's samples and
// truth assemble into one frame per tick; a piece is used only from a writer in the vehicle's
// partition, on the platoon's announced schedule and from the vehicle's one owner; a second
// writer is a duplicate source, an id outside the roster an unknown vehicle, a silent vehicle
// is lost (STALE) and restored; the status and the end of the run.
#include "platoon_monitor.hpp"

#include <gtest/gtest.h>
#include <prometheus/registry.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "discovery_fakes.hpp"
#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::services {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using Clock = PlatoonMonitor::Clock;

constexpr char kScenario[] = FDI_SOURCE_DIR "/deploy/scenarios/paper_c.yaml";  // 3 vehicles
constexpr int kVehicles = 3;
constexpr double kDurationS = 3.0;  // 300 ticks of 10 ms
constexpr std::int64_t kTicks = 300;
constexpr std::int64_t kEpochUnixMs = 1'700'000'000'000;  // the platoon's tick 0
constexpr std::int64_t kTickMs = 10;                      // at time-scale 1

// The writer `entity` of participant `participant` (a GUID prefix names the participant).
GUID_t Guid(std::uint8_t participant, std::uint8_t entity = 1) {
  return discovery_fakes::WriterGuid(participant, entity);
}

PlatoonMonitor::SampleInfo From(const GUID_t& writer) {
  PlatoonMonitor::SampleInfo info;
  info.valid_data = true;
  info.publication_handle = eprosima::fastrtps::rtps::InstanceHandle_t(writer);
  return info;
}

// The platoon of paper scenario C, simulated tick by tick, fed to a PlatoonMonitor as its
// agents' writers would feed it; steady time advances with the ticks (one tick per 10 ms).
class PlatoonMonitorTest : public ::testing::Test {
 protected:
  PlatoonMonitorTest() : simulator_(scenario::LoadScenarioFile(kScenario).sim) {
    run_.scenario = kScenario;
    run_.duration_s = kDurationS;
    // Each vehicle's agent: participant v + 1, its writer in the vehicle's partition.
    for (int v = 0; v < kVehicles; ++v) {
      Announce(AgentOf(v), {VehiclePartition(0, v)});
      truth_writer_.push_back(Guid(static_cast<std::uint8_t>(v + 1), 2));
      Announce(truth_writer_.back(), {VehiclePartition(0, v)});
    }
  }

  static GUID_t AgentOf(int v) { return Guid(static_cast<std::uint8_t>(v + 1)); }

  void Announce(const GUID_t& writer, const std::vector<std::string>& partitions) {
    discovery_fakes::Announce(&writers_, writer, partitions);
  }

  PlatoonMonitor& Monitor() {
    if (!monitor_) {
      PlatoonMonitor::Sinks sinks{[this](msg::Alarm& a) { alarms_.push_back(a); },
                                  [this](msg::FleetStatus& s) { statuses_.push_back(s); }};
      monitor_ =
          std::make_unique<PlatoonMonitor>(options_, run_, "run1", writers_, registry_, sinks);
    }
    return *monitor_;
  }

  void AnnounceTickZero(std::int64_t epoch_unix_ms = kEpochUnixMs, double time_scale = 1.0) {
    msg::PlatoonStart start;
    start.platoon_id(0);
    start.vehicle_id(0);
    start.epoch_unix_ms(epoch_unix_ms);
    start.time_scale(time_scale);
    start.ticks(kTicks);
    Monitor().OnStart(start);
  }

  // The time of tick k on the monitor's clocks (the wall clock on the platoon's schedule).
  Clock::time_point At(std::int64_t k) const {
    return Clock::time_point(std::chrono::hours(1)) + std::chrono::milliseconds(kTickMs * k);
  }

  // The next tick of the simulated platoon: each vehicle's sample (and truth) from its agent,
  // except the vehicles `silent` names; then a Step at the tick's time. Returns the tick.
  std::int64_t Tick(const std::vector<int>& silent = {}) {
    const sim::Frame& frame = simulator_.Step();
    PlatoonMonitor& m = Monitor();
    m.SetWallClock(kEpochUnixMs + kTickMs * frame.tick);
    for (int v = 0; v < kVehicles; ++v) {
      if (std::find(silent.begin(), silent.end(), v) != silent.end()) continue;
      m.OnTruth(Truth(frame, v), From(truth_writer_[static_cast<std::size_t>(v)]), At(frame.tick));
      m.OnSample(Sample(frame, v), From(AgentOf(v)), At(frame.tick));
    }
    m.Step(At(frame.tick));
    last_frame_ = frame;
    return frame.tick;
  }

  msg::SensorSample Sample(const sim::Frame& frame, int v) {
    msg::SensorSample s;
    ToMessage(frame.samples[static_cast<std::size_t>(v)], 0, seq_[static_cast<std::size_t>(v)]++, 0,
              &s);
    return s;
  }

  static msg::VehicleTruth Truth(const sim::Frame& frame, int v) {
    msg::VehicleTruth t;
    t.platoon_id(0);
    t.vehicle_id(static_cast<std::uint32_t>(v));
    t.tick(frame.tick);
    t.t_s(frame.t_s);
    t.length_m(0.25);
    FillTruthState(frame.truth[static_cast<std::size_t>(v)], &t);
    return t;
  }

  // A sample of vehicle `v` for tick `tick` (the readings of the last simulated frame, none
  // before the first).
  msg::SensorSample SampleAt(int v, std::int64_t tick) {
    sim::SensorSample readings;
    if (!last_frame_.samples.empty()) readings = last_frame_.samples[static_cast<std::size_t>(v)];
    readings.vehicle = v;
    readings.tick = tick;
    readings.t_s = 0.01 * static_cast<double>(tick);
    msg::SensorSample s;
    ToMessage(readings, 0, seq_[static_cast<std::size_t>(v)]++, 0, &s);
    return s;
  }

  int AlarmsOf(msg::AlarmEvent event, int vehicle) const {
    return static_cast<int>(std::count_if(alarms_.begin(), alarms_.end(), [&](const msg::Alarm& a) {
      return a.event() == event && a.vehicle() == vehicle;
    }));
  }

  RunSelection run_;
  PlatoonMonitorOptions options_;
  DiscoveredWriters writers_;
  prometheus::Registry registry_;
  std::vector<GUID_t> truth_writer_;
  std::vector<msg::Alarm> alarms_;
  std::vector<msg::FleetStatus> statuses_;
  std::unique_ptr<PlatoonMonitor> monitor_;
  sim::PlatoonSimulator simulator_;
  sim::Frame last_frame_;
  std::uint64_t seq_[kVehicles] = {};
};

TEST_F(PlatoonMonitorTest, TakesItsRosterAndRunFromTheScenario) {
  EXPECT_EQ(Monitor().platoon(), 0);
  EXPECT_EQ(Monitor().vehicles(), kVehicles);
  EXPECT_EQ(Monitor().ticks(), kTicks);
  EXPECT_EQ(Monitor().roadside(), RoadsidePiece::kVehicleTruth);
  EXPECT_FALSE(Monitor().processed_any());
  EXPECT_FALSE(Monitor().finished());
}

TEST_F(PlatoonMonitorTest, EveryVehiclesSamplesAssembleIntoOneFramePerTick) {
  AnnounceTickZero();
  for (int k = 0; k < 50; ++k) Tick();
  const MonitorCounters& c = Monitor().counters();
  // Each frame is released as soon as its last piece came (nothing waits for the frame wait).
  EXPECT_EQ(c.frames, 50u);
  EXPECT_EQ(c.samples, 50u * kVehicles);
  EXPECT_EQ(c.incomplete_frames, 0u);
  EXPECT_EQ(c.foreign_writer + c.unknown + c.invalid + c.late + c.duplicate + c.ahead, 0u);
  EXPECT_TRUE(Monitor().processed_any());
  EXPECT_TRUE(alarms_.empty());  // a healthy platoon, no fault before 28 s
  Monitor().PublishStatus(At(49), MonitorMatches());
  ASSERT_EQ(statuses_.size(), 1u);
  const msg::FleetStatus& s = statuses_.back();
  EXPECT_EQ(s.platoon_id(), 0u);
  EXPECT_EQ(s.tick(), 49);
  EXPECT_EQ(s.frames(), 50u);
  EXPECT_EQ(s.monitor_run(), "run1");
  EXPECT_FALSE(s.run_ended());
  ASSERT_EQ(s.vehicles().size(), static_cast<std::size_t>(kVehicles));
  for (const msg::VehicleStatus& v : s.vehicles()) {
    EXPECT_NE(v.state(), msg::VEHICLE_STALE) << v.vehicle_id();
    EXPECT_EQ(v.samples_received(), 50u) << v.vehicle_id();
    EXPECT_EQ(v.samples_lost(), 0u) << v.vehicle_id();
  }
}

TEST_F(PlatoonMonitorTest, NoStatusBeforeTheFirstFrame) {
  Monitor().PublishStatus(At(0), MonitorMatches());
  EXPECT_TRUE(statuses_.empty());
}

TEST_F(PlatoonMonitorTest, AFrameWaitsForAMissingVehicleOnlyUntilTheFrameWait) {
  AnnounceTickZero();
  Tick(/*silent=*/{2});
  EXPECT_EQ(Monitor().counters().frames, 0u);  // vehicle 2's pieces may still come
  const std::optional<Clock::time_point> due = Monitor().NextDeadline(At(0));
  ASSERT_TRUE(due.has_value());
  EXPECT_LE(*due, At(0) + std::chrono::milliseconds(100));  // frame_wait_s 0.1
  Monitor().Step(*due);
  EXPECT_EQ(Monitor().counters().frames, 1u);
  EXPECT_EQ(Monitor().counters().incomplete_frames, 1u);
}

TEST_F(PlatoonMonitorTest, NothingIsUsedBeforeTickZeroIsAnnounced) {
  for (int k = 0; k < 5; ++k) Tick();
  EXPECT_EQ(Monitor().counters().unscheduled, 5u * kVehicles);
  EXPECT_EQ(Monitor().counters().samples, 0u);
  EXPECT_EQ(Monitor().counters().frames, 0u);
  // Once it is, the platoon's pieces are taken.
  AnnounceTickZero();
  Tick();
  EXPECT_EQ(Monitor().counters().samples, static_cast<std::uint64_t>(kVehicles));
  EXPECT_EQ(Monitor().counters().frames, 1u);
}

TEST_F(PlatoonMonitorTest, AScheduleThatCannotBeFollowedIsIgnored) {
  AnnounceTickZero(/*epoch_unix_ms=*/1700000000);  // seconds, not ms
  AnnounceTickZero(kEpochUnixMs, /*time_scale=*/0.0);
  Tick();
  EXPECT_EQ(Monitor().counters().unscheduled, static_cast<std::uint64_t>(kVehicles));
  EXPECT_EQ(Monitor().counters().samples, 0u);
}

TEST_F(PlatoonMonitorTest, TheFirstTickZeroAnnouncedIsFollowedNotALaterOne) {
  AnnounceTickZero();
  // An hour earlier: followed, it would make tick 500 long due.
  AnnounceTickZero(kEpochUnixMs - 3'600'000);
  Tick();
  Monitor().SetWallClock(kEpochUnixMs);
  // Tick 500 is 5 s ahead of the schedule followed (more than kScheduleSkewS).
  Monitor().OnSample(SampleAt(0, 500), From(AgentOf(0)), At(1));
  EXPECT_EQ(Monitor().counters().ahead, 1u);
  EXPECT_EQ(Monitor().counters().samples, static_cast<std::uint64_t>(kVehicles));
}

TEST_F(PlatoonMonitorTest, AWriterAheadOfTheScheduleNeverOwnsTheVehicle) {
  AnnounceTickZero();
  const GUID_t rogue = Guid(9);
  Announce(rogue, {VehiclePartition(0, 1)});  // in the vehicle's partition, started first
  Monitor().SetWallClock(kEpochUnixMs);
  Monitor().OnSample(SampleAt(1, 100000), From(rogue), At(0));
  EXPECT_EQ(Monitor().counters().ahead, 1u);
  EXPECT_EQ(Monitor().counters().samples, 0u);
  // Disqualified: even its samples on the schedule are refused, and the agent owns vehicle 1.
  Monitor().OnSample(SampleAt(1, 0), From(rogue), At(0));
  EXPECT_EQ(Monitor().counters().foreign_writer, 1u);
  EXPECT_EQ(Monitor().counters().samples, 0u);
  Tick();
  EXPECT_EQ(Monitor().counters().samples, static_cast<std::uint64_t>(kVehicles));
  EXPECT_EQ(Monitor().counters().frames, 1u);
}

TEST_F(PlatoonMonitorTest, AWriterOutsideTheVehiclesPartitionIsRefused) {
  AnnounceTickZero();
  // Before vehicle 1's agent is heard (it owns nothing yet): vehicle 2's agent writing samples
  // that claim vehicle 1, a writer never discovered, one in two partitions.
  const GUID_t two_partitions = Guid(8);
  Announce(two_partitions, {VehiclePartition(0, 1), VehiclePartition(0, 2)});
  Monitor().SetWallClock(kEpochUnixMs);
  for (const GUID_t& writer : {AgentOf(2), Guid(7), two_partitions}) {
    Monitor().OnSample(SampleAt(1, 0), From(writer), At(0));
  }
  EXPECT_EQ(Monitor().counters().foreign_writer, 3u);
  EXPECT_EQ(Monitor().counters().samples, 0u);
  // None of them took the vehicle: its agent's samples are taken, not duplicates.
  Tick();
  EXPECT_EQ(Monitor().counters().foreign_writer, 3u);
  EXPECT_EQ(Monitor().counters().duplicate, 0u);
  EXPECT_EQ(Monitor().counters().samples, static_cast<std::uint64_t>(kVehicles));
  EXPECT_EQ(Monitor().counters().frames, 1u);
  // Another writer claiming the vehicle, then its owner talking: a duplicate source.
  EXPECT_EQ(AlarmsOf(msg::EVENT_DUPLICATE_SOURCE, 1), 1);
}

TEST_F(PlatoonMonitorTest, TruthOutsideTheVehiclesPartitionIsNotUsed) {
  AnnounceTickZero();
  const sim::Frame& frame = simulator_.Step();
  PlatoonMonitor& m = Monitor();
  m.SetWallClock(kEpochUnixMs);
  for (int v = 0; v < kVehicles; ++v) {
    m.OnSample(Sample(frame, v), From(AgentOf(v)), At(0));
    // Vehicle 2's truth from vehicle 0's truth writer.
    m.OnTruth(Truth(frame, v), From(truth_writer_[v == 2 ? 0 : static_cast<std::size_t>(v)]),
              At(0));
  }
  m.Step(At(0));
  EXPECT_EQ(m.counters().frames, 0u);  // vehicle 2's truth is still awaited
  m.OnTruth(Truth(frame, 2), From(truth_writer_[2]), At(0));
  m.Step(At(0));
  EXPECT_EQ(m.counters().frames, 1u);
}

TEST_F(PlatoonMonitorTest, ASecondWriterOfAVehicleIsADuplicateSource) {
  AnnounceTickZero();
  const GUID_t second = Guid(9);
  Announce(second, {VehiclePartition(0, 1)});  // a second agent configured as vehicle 1
  std::int64_t k = 0;
  for (int i = 0; i < 10; ++i) {
    k = Tick();
    Monitor().OnSample(SampleAt(1, k + 1), From(second), At(k));
  }
  EXPECT_EQ(Monitor().counters().foreign_writer, 10u);
  EXPECT_EQ(Monitor().counters().samples, 10u * kVehicles);  // the owner's, all of them
  EXPECT_EQ(Monitor().counters().duplicate, 0u);
  EXPECT_EQ(AlarmsOf(msg::EVENT_DUPLICATE_SOURCE, 1), 1);
  EXPECT_EQ(AlarmsOf(msg::EVENT_DUPLICATE_SOURCE_CLEARED, 1), 0);
  // The second writer stops: the alarm clears after duplicate_clear_s (1 s).
  for (int i = 0; i < 150; ++i) Tick();
  EXPECT_EQ(AlarmsOf(msg::EVENT_DUPLICATE_SOURCE_CLEARED, 1), 1);
  EXPECT_EQ(AlarmsOf(msg::EVENT_DUPLICATE_SOURCE, 1), 1);
}

TEST_F(PlatoonMonitorTest, ARestartedAgentTakesItsVehicleOverOnceTheOldWriterIsLost) {
  AnnounceTickZero();
  for (int i = 0; i < 5; ++i) Tick();
  // Vehicle 1's agent restarted: a new participant, in the vehicle's partition.
  const GUID_t restarted = Guid(9);
  Announce(restarted, {VehiclePartition(0, 1)});
  const std::uint64_t samples = Monitor().counters().samples;
  Monitor().OnSample(SampleAt(1, 5), From(restarted), At(5));
  EXPECT_EQ(Monitor().counters().foreign_writer, 1u);  // the old owner was heard just now
  // The old agent's sample writer lost its liveliness (a writer of the same participant).
  Monitor().ReleaseLostWriter(eprosima::fastrtps::rtps::InstanceHandle_t(Guid(2, 7)));
  Monitor().OnSample(SampleAt(1, 5), From(restarted), At(5));
  EXPECT_EQ(Monitor().counters().foreign_writer, 1u);
  EXPECT_EQ(Monitor().counters().samples, samples + 1);
  // The old writer is no longer the owner.
  Monitor().OnSample(SampleAt(1, 6), From(AgentOf(1)), At(6));
  EXPECT_EQ(Monitor().counters().foreign_writer, 2u);
}

TEST_F(PlatoonMonitorTest, VehiclesOutsideTheRosterRaiseTheUnknownVehicleAlarmOnce) {
  AnnounceTickZero();
  Tick();
  msg::SensorSample s = SampleAt(0, 1);
  for (std::uint32_t id : {7u, 7u, 8u}) {
    s.vehicle_id(id);
    Monitor().OnSample(s, From(AgentOf(0)), At(1));
  }
  Tick();
  EXPECT_EQ(Monitor().counters().unknown, 3u);
  EXPECT_EQ(Monitor().counters().samples, 2u * kVehicles);
  // Once per run, about no roster vehicle.
  EXPECT_EQ(AlarmsOf(msg::EVENT_UNKNOWN_VEHICLE, -1), 1);
  EXPECT_EQ(alarms_.size(), 1u);
}

// On a motorway, a roster vehicle beyond the RSU's range is out of range, not unknown; an id
// outside the roster is unknown wherever it is.
TEST_F(PlatoonMonitorTest, OnAMotorwayAVehicleBeyondTheRangeIsOutOfRangeAnUnknownIdUnknown) {
  motorway::MotorwayPlatoon road;
  road.vehicles = kVehicles;
  road.start_m = 0;
  road.gap_m = 25;  // vehicle i at −25·i m
  road.speed = {{INFINITY, 0.0}};
  motorway::Rsu rsu;
  rsu.name = "rsu_a";
  rsu.range_m = 30;  // reaches vehicles 0 and 1
  Monitor().JoinMotorway("rsu_a", motorway::RadioRange(road, rsu));
  AnnounceTickZero();
  Tick();
  msg::SensorSample s = SampleAt(0, 1);
  for (std::uint32_t id : {7u, 8u}) {
    s.vehicle_id(id);
    Monitor().OnSample(s, From(AgentOf(0)), At(1));
  }
  Tick();
  EXPECT_EQ(Monitor().counters().unknown, 2u);
  // Vehicle 2's sample and truth of both ticks.
  EXPECT_EQ(Monitor().counters().out_of_range, 4u);
  EXPECT_EQ(Monitor().counters().samples, 2u * (kVehicles - 1));
  EXPECT_FALSE(Monitor().HearsAll());
  EXPECT_FALSE(Monitor().publishing());
}

// On a motorway an RSU hears the platoon once each vehicle's samples arrive in 90 % of the last
// 0.5 s of frames: a vehicle a quarter of whose samples are lost (a radio fading out) is never
// silent, yet not heard well enough to take the platoon; once heard, it stays heard until fewer
// than half arrive.
TEST_F(PlatoonMonitorTest, OnAMotorwayAVehicleHeardOnlyNowAndThenIsNotHeard) {
  Monitor().JoinMotorway("rsu_a", std::nullopt);
  AnnounceTickZero();
  for (int i = 0; i < 100; ++i) Tick(i % 4 == 0 ? std::vector<int>{1} : std::vector<int>{});
  EXPECT_FALSE(Monitor().HearsAll());
  EXPECT_EQ(AlarmsOf(msg::EVENT_COMMUNICATION_LOST, 1), 0);
  for (int i = 0; i < 100; ++i) Tick();
  EXPECT_TRUE(Monitor().HearsAll());
  const double since = Monitor().hearing_since_t_s();
  for (int i = 0; i < 100; ++i) Tick(i % 4 == 0 ? std::vector<int>{1} : std::vector<int>{});
  EXPECT_TRUE(Monitor().HearsAll()) << "3 of 4 samples: still heard";
  EXPECT_EQ(Monitor().hearing_since_t_s(), since);
  for (int i = 0; i < 100; ++i) Tick(i % 4 != 0 ? std::vector<int>{1} : std::vector<int>{});
  EXPECT_FALSE(Monitor().HearsAll()) << "1 of 4";
}

// Off a motorway nothing is handed over: the same losses leave every vehicle heard.
TEST_F(PlatoonMonitorTest, OffAMotorwayAVehicleHeardNowAndThenIsHeard) {
  AnnounceTickZero();
  for (int i = 0; i < 200; ++i) Tick(i % 4 == 0 ? std::vector<int>{1} : std::vector<int>{});
  EXPECT_TRUE(Monitor().HearsAll());
}

TEST_F(PlatoonMonitorTest, ImpossibleTicksAndTimesAreInvalid) {
  AnnounceTickZero();
  Tick();
  msg::SensorSample s = SampleAt(0, 1);
  s.t_s(0.5);  // tick 1 is at 0.01 s
  Monitor().OnSample(s, From(AgentOf(0)), At(1));
  s = SampleAt(0, 1);
  s.t_s(std::nan(""));
  Monitor().OnSample(s, From(AgentOf(0)), At(1));
  Monitor().OnSample(SampleAt(0, -1), From(AgentOf(0)), At(1));
  EXPECT_EQ(Monitor().counters().invalid, 3u);
  EXPECT_EQ(Monitor().counters().samples, static_cast<std::uint64_t>(kVehicles));
}

TEST_F(PlatoonMonitorTest, LateAndDuplicateSamplesAreCountedNotFused) {
  AnnounceTickZero();
  Tick();
  Monitor().OnSample(SampleAt(0, 0), From(AgentOf(0)), At(1));  // frame 0 was released
  EXPECT_EQ(Monitor().counters().late, 1u);
  Monitor().OnSample(SampleAt(0, 1), From(AgentOf(0)), At(1));
  Monitor().OnSample(SampleAt(0, 1), From(AgentOf(0)), At(1));
  EXPECT_EQ(Monitor().counters().duplicate, 1u);
  EXPECT_EQ(Monitor().counters().samples, kVehicles + 1u);
}

TEST_F(PlatoonMonitorTest, ASilentVehicleIsLostStaleAndRestoredWhenHeardAgain) {
  AnnounceTickZero();
  for (int i = 0; i < 20; ++i) Tick();
  // Vehicle 2 goes silent while the others go on, past the silence timeout (0.3 s).
  for (int i = 0; i < 60; ++i) Tick(/*silent=*/{2});
  EXPECT_EQ(AlarmsOf(msg::EVENT_COMMUNICATION_LOST, 2), 1);
  EXPECT_EQ(AlarmsOf(msg::EVENT_COMMUNICATION_LOST, 0), 0);
  EXPECT_EQ(AlarmsOf(msg::EVENT_COMMUNICATION_LOST, 1), 0);
  // Its frames are released without it and without waiting for it once it is lost.
  EXPECT_EQ(Monitor().counters().frames, 80u);
  const std::int64_t k = 79;
  Monitor().PublishStatus(At(k), MonitorMatches());
  ASSERT_FALSE(statuses_.empty());
  EXPECT_EQ(statuses_.back().vehicles()[2].state(), msg::VEHICLE_STALE);
  EXPECT_NE(statuses_.back().vehicles()[1].state(), msg::VEHICLE_STALE);
  // Heard again: restored, and no longer STALE.
  for (int i = 0; i < 5; ++i) Tick();
  EXPECT_EQ(AlarmsOf(msg::EVENT_COMMUNICATION_RESTORED, 2), 1);
  Monitor().PublishStatus(At(84), MonitorMatches());
  EXPECT_NE(statuses_.back().vehicles()[2].state(), msg::VEHICLE_STALE);
}

TEST_F(PlatoonMonitorTest, FinishedOnceEveryTickOfTheRunIsReleased) {
  AnnounceTickZero();
  for (std::int64_t k = 0; k < kTicks - 1; ++k) Tick();
  EXPECT_FALSE(Monitor().finished());
  Tick();
  EXPECT_EQ(Monitor().counters().frames, static_cast<std::uint64_t>(kTicks));
  EXPECT_TRUE(Monitor().finished());
  Monitor().PublishStatus(At(kTicks), MonitorMatches(), /*run_ended=*/true);
  ASSERT_FALSE(statuses_.empty());
  EXPECT_TRUE(statuses_.back().run_ended());
  EXPECT_EQ(statuses_.back().tick(), kTicks - 1);
}

// The run's last ticks lost (a fade at the end, the agents gone): finished once the last tick
// was due kEndGraceS ago and every vehicle has been silent kEndGraceS since, not before; never
// while one still speaks.
TEST_F(PlatoonMonitorTest, FinishedWhenTheRunsLastTicksNeverCome) {
  AnnounceTickZero();
  const std::int64_t heard = kTicks - 50;
  for (std::int64_t k = 0; k < heard; ++k) Tick();
  EXPECT_FALSE(Monitor().finished());
  const auto at_ms = [&](double after_end_s) {
    return kEpochUnixMs + kTickMs * (kTicks - 1) + static_cast<std::int64_t>(after_end_s * 1000);
  };
  const auto steady = [&](double after_end_s) {
    return At(kTicks - 1) +
           std::chrono::milliseconds(static_cast<std::int64_t>(after_end_s * 1000));
  };
  Monitor().SetWallClock(at_ms(0.5));
  Monitor().Step(steady(0.5));
  EXPECT_FALSE(Monitor().finished()) << "the end was due 0.5 s ago: its ticks may still come";
  Monitor().SetWallClock(at_ms(PlatoonMonitor::kEndGraceS + 0.1));
  Monitor().Step(steady(PlatoonMonitor::kEndGraceS + 0.1));
  EXPECT_FALSE(Monitor().finished()) << "silent together only from now on";
  Monitor().SetWallClock(at_ms(2 * PlatoonMonitor::kEndGraceS + 0.2));
  Monitor().Step(steady(2 * PlatoonMonitor::kEndGraceS + 0.2));
  EXPECT_TRUE(Monitor().finished()) << "every vehicle silent for the grace, the end due long ago";
  EXPECT_LT(Monitor().counters().frames, static_cast<std::uint64_t>(kTicks));
}

TEST_F(PlatoonMonitorTest, NotFinishedWhileAVehicleStillSpeaksAfterTheEnd) {
  AnnounceTickZero();
  for (std::int64_t k = 0; k < kTicks - 50; ++k) Tick({});
  // Vehicle 0 keeps writing ticks the others lost; the end was due long ago.
  for (std::int64_t k = kTicks - 50; k < kTicks - 1; ++k) Tick({1, 2});
  Monitor().SetWallClock(kEpochUnixMs + kTickMs * kTicks + 10'000);
  Monitor().Step(At(kTicks - 2) + std::chrono::milliseconds(100));
  EXPECT_FALSE(Monitor().finished()) << "vehicle 0 was heard 0.1 s ago";
}

TEST_F(PlatoonMonitorTest, NotFinishedWhenItDoesNotExitAtTheEnd) {
  options_.exit_at_end = false;
  AnnounceTickZero();
  for (std::int64_t k = 0; k < kTicks; ++k) Tick();
  EXPECT_FALSE(Monitor().finished());
}

TEST(PlatoonMonitorOptions, BadOptionsAreRefusedWithTheirName) {
  DiscoveredWriters writers;
  prometheus::Registry registry;
  RunSelection run;
  run.scenario = kScenario;
  const auto refusal = [&](const PlatoonMonitorOptions& o) -> std::string {
    try {
      PlatoonMonitor m(o, run, "run1", writers, registry, {});
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "accepted";
  };
  PlatoonMonitorOptions o;
  o.frame_wait_s = 0.0;
  EXPECT_NE(refusal(o).find("--frame-wait"), std::string::npos);
  o = {};
  o.liveness.silence_timeout_s = -1.0;
  EXPECT_NE(refusal(o).find("--silence-timeout"), std::string::npos);
  o = {};
  o.max_frame_wait_s = 0.05;
  EXPECT_NE(refusal(o).find("--max-frame-wait"), std::string::npos);
  o = {};
  o.gap_hold_s = -0.1;
  EXPECT_NE(refusal(o).find("--gap-hold"), std::string::npos);
  o = {};
  o.network_window_s = 0.0;
  EXPECT_NE(refusal(o).find("--network-window"), std::string::npos);
}

}  // namespace
}  // namespace fdi::services
