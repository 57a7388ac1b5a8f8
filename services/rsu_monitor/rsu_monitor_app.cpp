#include "rsu_monitor_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <ctime>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <random>
#include <set>

#include "fdi/common/error.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/steady_seconds.hpp"
#include "fdi/services/topics.hpp"
#include "handover_state.hpp"
#include "motorway_file.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string NewRunId() {
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

}  // namespace

RsuMonitorApp::RsuMonitorApp(RsuMonitorConfig config) : config_(std::move(config)) {
  std::optional<motorway::Motorway> road;
  const motorway::Rsu* rsu = nullptr;
  if (config_.motorway) {
    road = motorway::LoadMotorway(config_.motorway->file);
    std::string names;
    for (const motorway::Rsu& r : road->rsus) {
      names += (names.empty() ? "" : ", ") + r.name;
      if (r.name == config_.motorway->rsu) rsu = &r;
    }
    if (rsu == nullptr) {
      throw InvalidArgument(config_.motorway->file + " has no RSU '" + config_.motorway->rsu +
                            "' (its RSUs: " + names + ")");
    }
    // Every platoon of the road, for its whole run.
    config_.fleet.clear();
    for (const motorway::MotorwayPlatoon& p : road->platoons) {
      RunSelection r;
      r.scenario = p.scenario;
      r.platoon = p.platoon;
      r.duration_s = road->duration_s;
      config_.fleet.push_back(r);
    }
  }
  if (config_.fleet.empty()) config_.fleet.push_back(config_.run);
  std::set<int> ids;
  for (const RunSelection& r : config_.fleet) {
    if (!ids.insert(r.platoon).second) {
      throw InvalidArgument("platoon " + std::to_string(r.platoon) + " is listed twice");
    }
  }
  const bool fleet = config_.fleet.size() > 1;
  if (fleet && config_.options.replay) {
    throw InvalidArgument("--replay is for a monitor of one platoon");
  }
  // Before DDS: a taken metrics port fails at once.
  metrics_endpoint_ = std::make_unique<MetricsEndpoint>(config_.metrics);
  if (metrics_endpoint_->serving()) spdlog::info("metrics: {}", metrics_endpoint_->url());
  const int first = config_.fleet.front().platoon;
  config_.node.name = rsu != nullptr ? "rsu_monitor_" + rsu->name
                      : fleet        ? "rsu_monitor_fleet"
                                     : "rsu_monitor_" + std::to_string(first);
  if (config_.node.identity.empty())
    config_.node.identity = "p" + std::to_string(first) + "_monitor";
  // The node before the platoons (they check writers against its discovery), its readers
  // after them (the platoons' partitions).
  node_ = std::make_unique<DdsNode>(config_.node);
  // This run's id: in every alarm and status, so consoles tell a restarted monitor's run.
  monitor_run_ = NewRunId();
  PlatoonMonitor::Sinks sinks{[this](msg::Alarm& a) { alarm_writer_->write(&a); },
                              [this](msg::FleetStatus& s) { status_writer_->write(&s); }};
  std::vector<std::string> vehicles, roadside;
  for (const RunSelection& r : config_.fleet) {
    platoons_.push_back(std::make_unique<PlatoonMonitor>(
        config_.options, r, monitor_run_, node_->discovered_writers(),
        metrics_endpoint_->registry(), sinks,
        fleet ? "platoon " + std::to_string(r.platoon) + ": " : ""));
    by_id_[static_cast<std::uint32_t>(r.platoon)] = platoons_.back().get();
    if (rsu != nullptr) {
      std::optional<motorway::RadioRange> range;
      if (config_.motorway->emulate_range) range.emplace(road->platoon(r.platoon), *rsu);
      platoons_.back()->JoinMotorway(rsu->name, range);
      coordinators_[r.platoon] =
          std::make_unique<HandoverCoordinator>(rsu->name, HandoverCoordinator::Options{});
    }
    clocks_[r.platoon] = std::make_unique<PlatoonClock>();
    platoons_.back()->SetPlatoonClock(clocks_[r.platoon].get());
    // Every vehicle partition of the platoon (unknown vehicle ids included).
    vehicles.push_back(VehiclePartitionPattern(r.platoon));
    roadside.push_back(RoadsidePartition(r.platoon));
  }
  const RoadsidePiece piece = platoons_.front()->roadside();
  sample_reader_ =
      node_->CreateReader(node_->topic<msg::SensorSamplePubSubType>(kSensorSampleTopic),
                          SensorSampleReaderQos(), &sample_events_, vehicles);
  if (piece == RoadsidePiece::kVehicleTruth) {
    truth_reader_ =
        node_->CreateReader(node_->topic<msg::VehicleTruthPubSubType>(kVehicleTruthTopic),
                            VehicleTruthReaderQos(), &truth_events_, vehicles);
  }
  if (piece == RoadsidePiece::kScan) {
    scan_reader_ =
        node_->CreateReader(node_->topic<msg::RoadsideScanPubSubType>(kRoadsideScanTopic),
                            RoadsideScanReaderQos(), &scan_events_, roadside);
    spdlog::info("roadside spacings from {} (partition {}{})", kRoadsideScanTopic, roadside.front(),
                 roadside.size() > 1 ? " …" : "");
  }
  start_reader_ = node_->CreateReader(node_->topic<msg::PlatoonStartPubSubType>(kPlatoonStartTopic),
                                      PlatoonStartReaderQos(), &start_events_);
  alarm_writer_ =
      node_->CreateWriter(node_->topic<msg::AlarmPubSubType>(kAlarmTopic), AlarmWriterQos());
  // Every agent of each platoon answers: the platoon clock, and each vehicle's host clock.
  ClockService::Options clock_options;
  clock_options.requester = "rsu_monitor." + monitor_run_;
  clock_options.ask_every_agent = true;
  std::map<int, PlatoonClock*> followed;
  for (const auto& [platoon, clock] : clocks_) followed[platoon] = clock.get();
  clock_service_ =
      std::make_unique<ClockService>(*node_, clock_listeners_, clock_options, followed);
  status_writer_ = node_->CreateWriter(node_->topic<msg::FleetStatusPubSubType>(kFleetStatusTopic),
                                       FleetStatusWriterQos());
  if (rsu != nullptr) {
    auto* coverage = node_->topic<msg::RsuCoveragePubSubType>(kRsuCoverageTopic);
    auto* handover = node_->topic<msg::MonitorHandoverPubSubType>(kMonitorHandoverTopic);
    coverage_reader_ = node_->CreateReader(coverage, MotorwayReaderQos(), &coverage_events_);
    handover_reader_ = node_->CreateReader(handover, MotorwayReaderQos(), &handover_events_);
    coverage_writer_ = node_->CreateWriter(coverage, MotorwayWriterQos());
    handover_writer_ = node_->CreateWriter(handover, MotorwayWriterQos());
    spdlog::info(
        "{} of motorway {} ({} m to {} m{}): responsible for a platoon only while it "
        "is the one that began to hear it last",
        rsu->name, road->name, rsu->position_m - rsu->range_m, rsu->position_m + rsu->range_m,
        config_.motorway->emulate_range ? ", its radio's range emulated" : "");
  }
}

void RsuMonitorApp::PublishCoverage(PlatoonMonitor& p) {
  const HandoverCoordinator& c = *coordinators_.at(p.platoon());
  msg::RsuCoverage m;
  m.platoon_id(static_cast<std::uint32_t>(p.platoon()));
  m.rsu(c.self());
  m.hears_all(p.HearsAll());
  m.hearing_since_t_s(p.hearing_since_t_s());
  m.responsible(c.holds());
  m.term(c.term());
  m.monitor_run(c.holds() ? p.monitor_run() : "");
  m.last_tick(p.last_processed_tick());
  m.handing_over_to(c.handing_over_to());
  m.handover_term(c.handing_over() ? c.handover_term() : 0);
  m.refused_term(c.refused_term());
  coverage_writer_->write(&m);
}

bool RsuMonitorApp::Adopt(const msg::MonitorHandover& m) {
  const int platoon = static_cast<int>(m.platoon_id());
  HandoverCoordinator& c = *coordinators_.at(platoon);
  if (!c.ShouldAdopt(m.term())) {
    spdlog::warn("platoon {}: a handover of term {} from {} ignored (term {} is known)", platoon,
                 m.term(), m.from_rsu(), c.term());
    return false;
  }
  const auto t0 = Clock::now();
  try {
    Of(m.platoon_id())
        ->Adopt(DecodeHandoverState(m.state()), m.monitor_run(), m.from_rsu().to_string(),
                m.last_status_unix_ns());
  } catch (const InvalidArgument& e) {
    spdlog::error("platoon {}: the handover from {} cannot be adopted: {} (it takes it back)",
                  platoon, m.from_rsu(), e.what());
    c.Refused(m.term());
    return true;
  }
  c.Adopted(m.term(), m.from_rsu().to_string());
  // Its first status at once: the monitoring gap is the handover's delivery.
  Of(m.platoon_id())->PublishStatus(Clock::now(), Matches());
  spdlog::info(
      "platoon {}: taken over from {} (term {}, run {}) after its frame {}: {} bytes, restored "
      "and run up to now in {:.2f} ms",
      platoon, m.from_rsu(), m.term(), m.monitor_run(), m.tick(), m.state().size(),
      1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
  return true;
}

void RsuMonitorApp::StepMotorway(Clock::time_point now) {
  if (coordinators_.empty()) return;
  {
    msg::RsuCoverage m;
    SampleInfo info;
    while (coverage_reader_->take_next_sample(&m, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto it = coordinators_.find(static_cast<int>(m.platoon_id()));
      if (it == coordinators_.end()) continue;
      CoverageClaim claim;
      claim.rsu = m.rsu().to_string();
      claim.hears_all = m.hears_all();
      claim.hearing_since_t_s = m.hearing_since_t_s();
      claim.responsible = m.responsible();
      claim.term = m.term();
      claim.handing_over_to = m.handing_over_to().to_string();
      claim.handover_term = m.handover_term();
      claim.refused_term = m.refused_term();
      it->second->OnPeer(claim, now);
    }
  }
  std::set<int> changed;
  {
    msg::MonitorHandover m;
    SampleInfo info;
    while (handover_reader_->take_next_sample(&m, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto it = coordinators_.find(static_cast<int>(m.platoon_id()));
      if (it == coordinators_.end() || m.to_rsu() != it->second->self()) continue;
      pending_[it->first] = {m, now};
    }
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    const HandoverCoordinator& c = *coordinators_.at(it->first);
    const msg::MonitorHandover& m = it->second.message;
    const CoverageClaim* sender = c.PeerClaim(m.from_rsu().to_string());
    if (sender != nullptr && sender->handing_over_to == c.self() &&
        sender->handover_term == m.term()) {
      if (Adopt(m)) changed.insert(it->first);
    } else if (now - it->second.received <= SteadySeconds(c.options().lease_s)) {
      ++it;
      continue;
    } else {
      spdlog::warn(
          "platoon {}: a handover of term {} from {} dropped: its sender no longer "
          "hands the platoon over with it",
          it->first, m.term(), m.from_rsu());
    }
    it = pending_.erase(it);
  }
  for (const auto& p : platoons_) {
    HandoverCoordinator& c = *coordinators_.at(p->platoon());
    const HandoverCoordinator::Decision d =
        c.Decide(p->HearsAll(), p->hearing_since_t_s(), p->platoon_t_s(), now);
    switch (d.action) {
      case HandoverCoordinator::Action::kNone:
        continue;
      case HandoverCoordinator::Action::kClaim:
        p->Claim(NewRunId());
        c.Claimed(d.term);
        break;
      case HandoverCoordinator::Action::kHandOver: {
        const auto t0 = Clock::now();
        // Its last status of the platoon, up to the state's frame.
        p->PublishStatus(t0, Matches());
        const PlatoonHandoverState state = p->HandOver();
        msg::MonitorHandover m;
        m.platoon_id(static_cast<std::uint32_t>(p->platoon()));
        m.to_rsu(d.to);
        m.from_rsu(c.self());
        m.term(d.term);
        m.monitor_run(p->monitor_run());
        m.tick(state.tick);
        m.t_s(static_cast<double>(state.tick) * p->period_s());
        m.last_status_unix_ns(p->last_status_unix_ns());
        m.state(EncodeHandoverState(state));
        handover_writer_->write(&m);
        c.HandedOver(d.to, d.term);
        spdlog::info(
            "platoon {}: handed over to {} (term {}) after frame {}: {} bytes, saved and written "
            "in {:.2f} ms",
            p->platoon(), d.to, d.term, state.tick, m.state().size(),
            1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
        break;
      }
      case HandoverCoordinator::Action::kResume:
        p->Resume();
        c.Resumed();
        break;
      case HandoverCoordinator::Action::kYield:
        p->Yield();
        c.Yielded();
        break;
    }
    changed.insert(p->platoon());
  }
  const bool due = now >= next_coverage_;
  for (const auto& p : platoons_) {
    if (due || changed.count(p->platoon())) PublishCoverage(*p);
  }
  if (due) next_coverage_ = now + SteadySeconds(config_.status_period_s);
}

PlatoonMonitor* RsuMonitorApp::Of(std::uint32_t platoon_id) {
  const auto it = by_id_.find(platoon_id);
  return it == by_id_.end() ? nullptr : it->second;
}

MonitorMatches RsuMonitorApp::Matches() const {
  MonitorMatches m;
  m.sample_writers = MatchedWriters(sample_reader_);
  m.truth_writers = truth_reader_ ? MatchedWriters(truth_reader_) : 0;
  m.alarm_readers = MatchedReaders(alarm_writer_);
  m.status_readers = MatchedReaders(status_writer_);
  return m;
}

int RsuMonitorApp::Run() {
  for (const auto& p : platoons_) {
    spdlog::info("monitor of platoon {} ({} vehicles, {} ticks), run {}, detector {}", p->platoon(),
                 p->vehicles(), p->ticks(), monitor_run_, decision::ToString(p->detector()));
  }
  const double cpu0 = CpuSeconds();
  auto next_status = Clock::now();
  const auto all_finished = [&] {
    for (const auto& p : platoons_) {
      if (!p->finished()) return false;
    }
    return true;
  };
  // No polling: the loop sleeps until a piece arrives (the readers' listeners wake
  // it) or the next thing due without one — a frame's wait, a vehicle's silence timeout
  // (PlatoonMonitor::NextDeadline), the next status.
  auto wake_at = Clock::now();
  while (!ShutdownRequested()) {
    waker_.WaitUntil(wake_at);
    Drain<msg::PlatoonStart>(start_reader_,
                             [](PlatoonMonitor& p, const msg::PlatoonStart& m, const SampleInfo&,
                                Clock::time_point) { p.OnStart(m); });
    // A vehicle whose sample writer lost its liveliness (its agent died): a restarted agent's
    // new writers take its samples and truth over at once.
    for (const auto& lost : sample_events_.TakeLostWriters()) {
      for (const auto& p : platoons_) p->ReleaseLostWriter(lost);
    }
    Drain<msg::VehicleTruth>(truth_reader_, [](PlatoonMonitor& p, const auto& m, const auto& i,
                                               Clock::time_point t) { p.OnTruth(m, i, t); });
    Drain<msg::RoadsideScan>(scan_reader_, [](PlatoonMonitor& p, const auto& m, const auto& i,
                                              Clock::time_point t) { p.OnScan(m, i, t); });
    Drain<msg::SensorSample>(sample_reader_, [](PlatoonMonitor& p, const auto& m, const auto& i,
                                                Clock::time_point t) { p.OnSample(m, i, t); });
    const auto now = Clock::now();
    for (const auto& p : platoons_) p->SetWallClock(clocks_.at(p->platoon())->NowMsOrRealtime());
    for (const auto& p : platoons_) p->Step(now);
    StepMotorway(now);
    if (now >= next_status) {
      const MonitorMatches m = Matches();
      for (const auto& p : platoons_) {
        p->SetClocks(ViewOf(*clocks_.at(p->platoon()), clock_service_->Peers(p->platoon())));
      }
      for (const auto& p : platoons_) p->PublishStatus(now, m);
      next_status = now + SteadySeconds(config_.status_period_s);
    }
    if (all_finished()) break;
    wake_at = next_status;
    if (!coordinators_.empty()) wake_at = std::min(wake_at, next_coverage_);
    const auto after = Clock::now();
    for (const auto& p : platoons_) {
      if (const auto due = p->NextDeadline(after)) wake_at = std::min(wake_at, *due);
    }
  }
  const MonitorMatches m = Matches();
  for (const auto& p : platoons_) p->PublishStatus(Clock::now(), m, /*run_ended=*/true);
  // The last alarms and the statuses that say the run ended reach the consoles before the
  // participant goes (within linger_s for both).
  const auto linger_end = Clock::now() + SteadySeconds(config_.linger_s);
  alarm_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  const double left_s =
      std::max(0.0, std::chrono::duration<double>(linger_end - Clock::now()).count());
  status_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(left_s));
  const double cpu = CpuSeconds() - cpu0;
  std::uint64_t samples = 0;
  for (const auto& p : platoons_) samples += p->counters().samples;
  for (const auto& p : platoons_) p->LogSummary(cpu, samples);
  return kExitOk;
}

}  // namespace fdi::services
