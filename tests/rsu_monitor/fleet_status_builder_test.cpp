// FleetStatusBuilder: names from the pipeline's channels and libfdi's component table, one
// status per vehicle with its ratios, STALE for a silent vehicle, the counters.
#include "fleet_status_builder.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "fdi/residual/component_table.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::services {
namespace {

TEST(FleetStatusBuilder, CarriesTheNamesTheRatiosAndTheStates) {
  sim::SimulationConfig c;
  c.platoon = model::PlatoonParams::Uniform(4);
  c.duration_s = 1.0;
  pipeline::FdiPipeline fdi(pipeline::OptionsFor(c));
  sim::PlatoonSimulator simulator(c);
  std::vector<decision::FdiEvent> events;
  std::int64_t tick = 0;
  while (!simulator.done()) {
    const pipeline::MonitorFrame f = pipeline::ToMonitorFrame(simulator.Step());
    fdi.Step(f, &events);
    tick = f.tick;
  }
  FleetStatusBuilder b(2, fdi, "run7", 1700000000000);
  MonitorCounters counters;
  counters.frames = 100;
  counters.late = 3;
  counters.bridged_samples = 7;
  // Vehicle 2's stream: 4 of 100 numbers lost, latencies 1..96 ms; the others heard nothing.
  NetworkStats net(4);
  NetworkStats::Clock::time_point now{};
  double latency_ms = 0.0;
  for (std::uint64_t seq = 0; seq < 100; ++seq) {
    if (seq % 25 == 1) continue;
    now += std::chrono::milliseconds(10);
    net.Received(2, seq, 1e-3 * ++latency_ms, false, now);
  }
  net.Late(2);
  net.Duplicate(2);
  net.Frame(false, now);
  net.Frame(true, now);
  std::vector<LinkStats> links;
  for (int v = 0; v < 4; ++v) links.push_back(net.Link(v, now));
  const msg::FleetStatus& s = b.Build(
      tick, [](int v) { return v == 3; }, counters, links, net.Frames(now), net.window_s());
  EXPECT_EQ(s.platoon_id(), 2u);
  EXPECT_EQ(s.tick(), tick);
  // The run it belongs to; 1 s of frames from t = 0 is still within the 5 s warm-up.
  EXPECT_EQ(s.monitor_run(), "run7");
  EXPECT_EQ(s.monitor_started_unix_ms(), 1700000000000);
  EXPECT_DOUBLE_EQ(s.first_frame_t_s(), 0.0);
  EXPECT_FALSE(s.warmed_up());
  EXPECT_EQ(s.residual_name(), (std::vector<std::string>{"r1", "r2", "r3"}));
  EXPECT_EQ(s.spacing_m().size(), 3u);
  EXPECT_EQ(s.threshold().size(), 3u);
  ASSERT_EQ(s.component_residual_name().size(), residual::kComponentResidualTable.size());
  for (std::size_t r = 0; r < residual::kComponentResidualTable.size(); ++r) {
    EXPECT_EQ(s.component_residual_name()[r], residual::kComponentResidualTable[r].name);
    EXPECT_EQ(s.component_residual_label()[r], residual::kComponentResidualTable[r].label);
  }
  ASSERT_EQ(s.vehicles().size(), 4u);
  for (std::uint32_t v = 0; v < 4; ++v) {
    EXPECT_EQ(s.vehicles()[v].vehicle_id(), v);
    EXPECT_EQ(s.vehicles()[v].component_ratio().size(), s.component_residual_name().size());
  }
  // The leader has no front IR (R1) and the last vehicle no rear IR (R6): NaN.
  EXPECT_TRUE(std::isnan(s.vehicles()[0].component_ratio()[residual::kR1IrFront]));
  EXPECT_TRUE(std::isnan(s.vehicles()[3].component_ratio()[residual::kR6IrRear]));
  EXPECT_EQ(s.vehicles()[0].state(), msg::VEHICLE_OK);
  EXPECT_EQ(s.vehicles()[3].state(), msg::VEHICLE_STALE);
  EXPECT_EQ(s.frames(), 100u);
  EXPECT_EQ(s.late_samples(), 3u);
  // The network figures, per vehicle and of the window.
  const msg::VehicleStatus& v2 = s.vehicles()[2];
  EXPECT_DOUBLE_EQ(v2.loss_pct(), 4.0);
  EXPECT_DOUBLE_EQ(v2.latency_p50_ms(), 48.0);
  EXPECT_DOUBLE_EQ(v2.latency_p99_ms(), 96.0);
  EXPECT_EQ(v2.samples_received(), 96u);
  EXPECT_EQ(v2.samples_lost(), 4u);
  EXPECT_EQ(v2.late_samples(), 1u);
  EXPECT_EQ(v2.duplicate_samples(), 1u);
  EXPECT_EQ(v2.seq_restarts(), 0u);
  EXPECT_TRUE(std::isnan(s.vehicles()[0].loss_pct()));
  EXPECT_TRUE(std::isnan(s.vehicles()[0].latency_p50_ms()));
  EXPECT_EQ(s.vehicles()[0].samples_received(), 0u);
  EXPECT_DOUBLE_EQ(s.network_window_s(), 10.0);
  EXPECT_EQ(s.window_frames(), 2u);
  EXPECT_EQ(s.window_incomplete_frames(), 1u);
  EXPECT_EQ(s.bridged_samples(), 7u);
  EXPECT_NE(s.latency_method().find("clock"), std::string::npos);
}

}  // namespace
}  // namespace fdi::services
