#include "rsu_monitor_app.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <ctime>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <random>

#include "fdi/common/error.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

namespace {

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

constexpr double kOwnerTimeoutS = 5.0;

sim::SensorSample MissingSample(int vehicle, std::int64_t tick, double t_s) {
  sim::SensorSample s;
  s.vehicle = vehicle;
  s.tick = tick;
  s.t_s = t_s;
  return s;  // every reading NaN
}

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

RsuMonitorApp::RsuMonitorApp(RsuMonitorConfig config) : config_(std::move(config)) {
  scenario::ScenarioOverrides overrides;
  overrides.seed = config_.seed;
  overrides.vehicles = config_.vehicles;
  scenario_ = scenario::LoadScenarioFile(config_.scenario, overrides);
  if (config_.platoon < 0) throw InvalidArgument("--platoon must be ≥ 0");
  if (!(config_.frame_wait_s > 0) || !(config_.silence_timeout_s > 0)) {
    throw InvalidArgument("--frame-wait and --silence-timeout must be > 0");
  }
  n_ = scenario_.sim.platoon.vehicles();
  period_s_ = scenario_.sim.period_s;
  ticks_ = scenario_.sim.ticks();
  if (config_.duration_s) {
    if (!(*config_.duration_s > 0.0)) throw InvalidArgument("--duration must be > 0");
    ticks_ = std::min<std::int64_t>(
        ticks_, static_cast<std::int64_t>(std::ceil(*config_.duration_s / period_s_)));
  }
  // The same options as `fdi diagnose` (libfdi/cli/diagnosis_run.cpp).
  pipeline::PipelineOptions options;
  options.platoon = scenario_.sim.platoon;
  options.period_s = period_s_;
  options.fdi = scenario_.fdi;
  options.gps_rate_hz = scenario_.sim.noise.gps_rate_hz;
  pipeline_ = std::make_unique<pipeline::FdiPipeline>(options);
  roadside_ = std::make_unique<sim::RoadsideSensor>(scenario_.sim.seed, n_ - 1,
                                                    scenario_.sim.noise.roadside_m);
  if (config_.replay) {
    replay_ = std::make_unique<io::RunCsvReader>(*config_.replay);
    replay_has_frame_ = replay_->Next(&replay_frame_);
    if (replay_has_frame_ && replay_->vehicles() != n_) {
      throw InvalidArgument(*config_.replay + " has " + std::to_string(replay_->vehicles()) +
                            " vehicles, the scenario " + std::to_string(n_));
    }
  }
  slots_.resize(static_cast<std::size_t>(n_));
  frame_.samples.resize(static_cast<std::size_t>(n_));
  frame_.roadside_gap_m.resize(static_cast<std::size_t>(n_ - 1));
  true_gap_m_.resize(static_cast<std::size_t>(n_ - 1));
  events_.reserve(64);

  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  run_id_ = buf;

  config_.node.name = "rsu_monitor_" + std::to_string(config_.platoon);
  node_ = std::make_unique<DdsNode>(config_.node);
  sample_reader_ =
      node_->CreateReader(node_->topic<msg::SensorSamplePubSubType>(kSensorSampleTopic),
                          SensorSampleReaderQos(), &sample_events_);
  if (!config_.replay) {
    truth_reader_ =
        node_->CreateReader(node_->topic<msg::VehicleTruthPubSubType>(kVehicleTruthTopic),
                            VehicleTruthReaderQos(), &truth_events_);
  }
  alarm_writer_ = node_->CreateWriter(node_->topic<msg::AlarmPubSubType>(kAlarmTopic),
                                      AlarmWriterQos(), &alarm_events_);
  status_writer_ = node_->CreateWriter(node_->topic<msg::FleetStatusPubSubType>(kFleetStatusTopic),
                                       FleetStatusWriterQos(), &status_events_);
}

// The node goes first: its readers and writers still point at the listener members.
RsuMonitorApp::~RsuMonitorApp() { node_.reset(); }

bool RsuMonitorApp::AcceptWriter(Handle writer, bool* has_owner, Handle* owner,
                                 Clock::time_point* last, Clock::time_point now) const {
  // The first writer of a vehicle owns it; another one takes over only after the owner was
  // silent for kOwnerTimeout (an agent restarted), never while both talk: a flood of garbage
  // can delay the owner's samples past the silence timeout, and must not win the vehicle.
  if (*has_owner && *owner == writer) {
    *last = now;
    return true;
  }
  if (!*has_owner || now - *last > Seconds(kOwnerTimeoutS)) {
    if (*has_owner) spdlog::info("a new writer took over a vehicle after the old one went silent");
    *has_owner = true;
    *owner = writer;
    *last = now;
    return true;
  }
  return false;
}

RsuMonitorApp::Pending& RsuMonitorApp::PendingFor(std::int64_t tick, Clock::time_point now) {
  auto [it, inserted] = pending_.try_emplace(tick);
  Pending& p = it->second;
  if (inserted) {
    p.first_arrival = now;
    p.samples.resize(static_cast<std::size_t>(n_));
    p.have.assign(static_cast<std::size_t>(n_), 0);
    p.position_m.assign(static_cast<std::size_t>(n_), std::nan(""));
    p.have_truth.assign(static_cast<std::size_t>(n_), 0);
  }
  return p;
}

void RsuMonitorApp::DrainSamples(Clock::time_point now) {
  msg::SensorSample m;
  SampleInfo info;
  while (sample_reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (static_cast<int>(m.platoon_id()) != config_.platoon) continue;  // another platoon
    const std::int64_t id = m.vehicle_id();
    if (id >= n_) {
      ++counters_.unknown;
      if (unknown_ids_.insert(id).second) {
        spdlog::warn("sample of vehicle {} which is not in the roster of {} vehicles: ignored", id,
                     n_);
      }
      if (!unknown_alarm_) {
        unknown_alarm_ = true;
        PublishCommunication(
            -1, "p" + std::to_string(config_.platoon) + "/communication/unknown_vehicle",
            "unknown_vehicle", true,
            "samples of vehicle id " + std::to_string(id) + " which is not in the roster");
      }
      continue;
    }
    Slot& slot = slots_[static_cast<std::size_t>(id)];
    if (!AcceptWriter(info.publication_handle, &slot.has_owner, &slot.owner, &slot.owner_last,
                      now)) {
      ++counters_.foreign_writer;
      slot.foreign_last = now;
      if (!slot.duplicate_alarm) {
        slot.duplicate_alarm = true;
        spdlog::warn("a second writer claims vehicle {}: its samples are ignored", id);
        PublishCommunication(static_cast<int>(id),
                             "p" + std::to_string(config_.platoon) + "/communication/v" +
                                 std::to_string(id) + "/duplicate_source",
                             "duplicate_source", true,
                             "two writers claim vehicle " + std::to_string(id));
      }
      continue;
    }
    const std::int64_t tick = m.tick();
    if (tick < 0 || tick >= ticks_ + 1000000 || !std::isfinite(m.t_s()) ||
        std::abs(m.t_s() - static_cast<double>(tick) * period_s_) > 0.5 * period_s_) {
      ++counters_.invalid;
      continue;
    }
    slot.last_heard = now;
    if (!slot.heard) spdlog::info("vehicle {} heard from at tick {}", id, tick);
    slot.heard = true;
    slot.last_tick = std::max(slot.last_tick, tick);
    if (!traffic_) {
      traffic_ = true;
      first_traffic_ = now;
    }
    if (slot.stale) {
      slot.stale = false;
      PublishCommunication(
          static_cast<int>(id),
          "p" + std::to_string(config_.platoon) + "/communication/v" + std::to_string(id),
          "communication_restored", false,
          "vehicle " + std::to_string(id) + " is heard from again");
    }
    if (tick <= last_emitted_) {
      ++counters_.late;
      continue;
    }
    Pending& p = PendingFor(tick, now);
    if (p.have[static_cast<std::size_t>(id)]) {
      ++counters_.duplicate;
      continue;
    }
    p.have[static_cast<std::size_t>(id)] = 1;
    p.samples[static_cast<std::size_t>(id)] = FromMessage(m);
    p.newest_stamp_ns = std::max(p.newest_stamp_ns, m.stamp_ns());
    max_tick_seen_ = std::max(max_tick_seen_, tick);
    ++counters_.samples;
  }
}

void RsuMonitorApp::DrainTruth(Clock::time_point now) {
  if (truth_reader_ == nullptr) return;
  msg::VehicleTruth t;
  SampleInfo info;
  while (truth_reader_->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || static_cast<int>(t.platoon_id()) != config_.platoon) continue;
    const std::int64_t id = t.vehicle_id();
    if (id >= n_ || t.tick() <= last_emitted_ || t.tick() < 0 || t.tick() >= ticks_ + 1000000) {
      continue;
    }
    Slot& slot = slots_[static_cast<std::size_t>(id)];
    if (!AcceptWriter(info.publication_handle, &slot.has_truth_owner, &slot.truth_owner,
                      &slot.truth_owner_last, now)) {
      continue;
    }
    if (!std::isfinite(t.position_m())) continue;
    Pending& p = PendingFor(t.tick(), now);
    p.position_m[static_cast<std::size_t>(id)] = t.position_m();
    p.have_truth[static_cast<std::size_t>(id)] = 1;
  }
}

void RsuMonitorApp::CheckSilence(Clock::time_point now) {
  if (!traffic_) return;
  const auto timeout = Seconds(config_.silence_timeout_s);
  if (rate_tick_ < 0) {
    rate_tick_ = max_tick_seen_;
    rate_time_ = now;
  } else if (now - rate_time_ >= Seconds(1.0)) {
    const double dt = std::chrono::duration<double>(now - rate_time_).count();
    const double rate = static_cast<double>(max_tick_seen_ - rate_tick_) / dt;
    tick_rate_ = tick_rate_ > 0.0 ? 0.5 * (tick_rate_ + rate) : rate;
    rate_tick_ = max_tick_seen_;
    rate_time_ = now;
  }
  const auto progressed = std::max<std::int64_t>(
      2, static_cast<std::int64_t>(0.5 * tick_rate_ * config_.silence_timeout_s));
  for (int v = 0; v < n_; ++v) {
    Slot& s = slots_[static_cast<std::size_t>(v)];
    if (s.duplicate_alarm && now - s.foreign_last > Seconds(1.0)) {
      s.duplicate_alarm = false;
      PublishCommunication(v,
                           "p" + std::to_string(config_.platoon) + "/communication/v" +
                               std::to_string(v) + "/duplicate_source",
                           "duplicate_source_cleared", false,
                           "only one writer claims vehicle " + std::to_string(v) + " again");
    }
    if (s.stale) continue;
    bool lost = false;
    if (s.heard) {
      // Silent while the others go on (or for long): a machine-wide stall is not a vehicle loss.
      const auto silent = now - s.last_heard;
      lost =
          silent > timeout && (max_tick_seen_ - s.last_tick >= progressed || silent > 4 * timeout);
    } else {
      lost = now - first_traffic_ > Seconds(config_.startup_grace_s);
    }
    if (!lost) continue;
    s.stale = true;
    PublishCommunication(
        v, "p" + std::to_string(config_.platoon) + "/communication/v" + std::to_string(v),
        "communication_lost", true,
        s.heard ? "vehicle " + std::to_string(v) + " went silent after tick " +
                      std::to_string(s.last_tick)
                : "vehicle " + std::to_string(v) + " was never heard from");
  }
}

void RsuMonitorApp::EmitReadyFrames(Clock::time_point now) {
  const auto wait = Seconds(config_.frame_wait_s);
  while (!pending_.empty()) {
    auto it = pending_.begin();
    Pending& p = it->second;
    bool complete = true;
    for (int v = 0; v < n_ && complete; ++v) {
      const Slot& s = slots_[static_cast<std::size_t>(v)];
      if (s.stale) continue;
      if (!p.have[static_cast<std::size_t>(v)]) complete = false;
      if (truth_reader_ != nullptr && !p.have_truth[static_cast<std::size_t>(v)]) complete = false;
    }
    if (!complete && now - p.first_arrival < wait) return;
    EmitFrame(it->first, p);
    last_emitted_ = it->first;
    pending_.erase(it);
  }
}

void RsuMonitorApp::EmitFrame(std::int64_t tick, Pending& p) {
  const double t = static_cast<double>(tick) * period_s_;
  frame_.tick = tick;
  frame_.t_s = t;
  bool incomplete = false;
  for (int v = 0; v < n_; ++v) {
    const auto i = static_cast<std::size_t>(v);
    if (p.have[i]) {
      frame_.samples[i] = p.samples[i];
      frame_.samples[i].vehicle = v;
      frame_.samples[i].tick = tick;
      frame_.samples[i].t_s = t;
    } else {
      frame_.samples[i] = MissingSample(v, tick, t);
      incomplete = true;
    }
  }
  if (replay_) {
    while (replay_has_frame_ && replay_frame_.tick < tick) {
      replay_has_frame_ = replay_->Next(&replay_frame_);
    }
    for (int j = 0; j < n_ - 1; ++j) {
      frame_.roadside_gap_m[static_cast<std::size_t>(j)] =
          replay_has_frame_ && replay_frame_.tick == tick
              ? replay_frame_.roadside_gap_m[static_cast<std::size_t>(j)]
              : std::nan("");
    }
  } else {
    // The roadside spacing sensor, emulated from the truth with noise (DESIGN §1): the only
    // use of truth in the monitor. NaN where a vehicle's truth is missing.
    const auto& L = scenario_.sim.platoon.length_m;
    for (int j = 0; j < n_ - 1; ++j) {
      const auto a = static_cast<std::size_t>(j), b = static_cast<std::size_t>(j + 1);
      true_gap_m_[a] = p.have_truth[a] && p.have_truth[b] ? p.position_m[a] - p.position_m[b] - L[b]
                                                          : std::nan("");
    }
    roadside_->Measure(true_gap_m_, &frame_.roadside_gap_m);
  }
  ++counters_.frames;
  if (incomplete) {
    ++counters_.incomplete_frames;
    if (counters_.incomplete_frames <= 5 || spdlog::should_log(spdlog::level::debug)) {
      std::string missing;
      for (int v = 0; v < n_; ++v) {
        if (!p.have[static_cast<std::size_t>(v)]) missing += " " + std::to_string(v);
      }
      spdlog::info("frame {} assembled without vehicle(s){}", tick, missing);
    }
  }
  events_.clear();
  try {
    pipeline_->Step(frame_, &events_);
  } catch (const std::exception& e) {
    spdlog::error("pipeline refused frame {}: {}", tick, e.what());
    return;
  }
  last_processed_tick_ = tick;
  for (const decision::FdiEvent& e : events_) HandleEvent(e, p);
}

std::string RsuMonitorApp::AlarmId(const decision::FdiEvent& e) const {
  using decision::EventType;
  std::string id = "p" + std::to_string(config_.platoon);
  switch (e.type) {
    case EventType::kAlarmRaised:
    case EventType::kAlarmCleared:
      if (e.level == decision::EventLevel::kSystem) return id + "/system/" + e.residual;
      return id + "/component/v" + std::to_string(e.vehicle) + "/" + e.residual;
    case EventType::kDiagnosis:
      return id + "/diagnosis/v" + std::to_string(e.vehicle) + "/" +
             (e.component.empty() ? std::string("unknown") : e.component);
    case EventType::kInvalidData:
    case EventType::kDataRestored:
      if (e.vehicle < 0) return id + "/data/d" + std::to_string(e.spacing) + "/" + e.component;
      return id + "/data/v" + std::to_string(e.vehicle) + "/" + e.component;
  }
  return id + "/other";
}

void RsuMonitorApp::HandleEvent(const decision::FdiEvent& e, const Pending& p) {
  using decision::EventType;
  // A silent vehicle is its own (communication) alarm and suppresses its other alarms; so does
  // a vehicle missing from this frame (its readings are absent, not wrong), and in simulation
  // one whose truth is missing (the emulated roadside spacings beside it are then absent).
  auto silent = [&](int v) {
    if (v < 0 || v >= n_) return false;
    const auto i = static_cast<std::size_t>(v);
    return slots_[i].stale || !p.have[i] || (truth_reader_ != nullptr && !p.have_truth[i]);
  };
  bool suppress = silent(e.vehicle);
  if (e.spacing >= 0 && (silent(e.spacing) || silent(e.spacing + 1))) suppress = true;
  const std::string id = AlarmId(e);
  const bool raising = e.type == EventType::kAlarmRaised || e.type == EventType::kInvalidData ||
                       e.type == EventType::kDiagnosis;
  if (!raising && active_.count(id) == 0) suppress = true;  // its raise was not published
  if (suppress) {
    ++counters_.suppressed_events;
    return;
  }
  FillAlarm(e, static_cast<std::uint32_t>(config_.platoon), &alarm_msg_);
  alarm_msg_.source_stamp_ns(p.newest_stamp_ns);
  if (raising && e.type != EventType::kDiagnosis) active_.insert(id);
  if (!raising) active_.erase(id);
  Publish(id, &alarm_msg_);
}

void RsuMonitorApp::Publish(const std::string& id, msg::Alarm* alarm) {
  alarm->alarm_id(id);
  alarm->monitor_run(run_id_);
  alarm->seq(++alarm_seq_[id]);
  alarm_writer_->write(alarm);
  ++counters_.alarms_published;
  spdlog::info("alarm {} #{} {} {}: {}", id, alarm->seq(), alarm->event(),
               StateName(alarm->state()), alarm->message());
}

void RsuMonitorApp::PublishCommunication(int vehicle, const std::string& id,
                                         const std::string& event, bool raised,
                                         const std::string& message) {
  msg::Alarm a;
  a.event(event);
  a.level(msg::LEVEL_COMMUNICATION);
  a.state(raised ? msg::STATE_RAISED : msg::STATE_CLEARED);
  a.platoon_id(static_cast<std::uint32_t>(config_.platoon));
  a.spacing(-1);
  a.vehicle(vehicle);
  a.value(std::nan(""));
  a.threshold(std::nan(""));
  a.onset_s(std::nan(""));
  a.t_s(static_cast<double>(std::max<std::int64_t>(last_processed_tick_, 0)) * period_s_);
  a.message(message);
  if (raised) {
    active_.insert(id);
  } else {
    active_.erase(id);
  }
  Publish(id, &a);
}

void RsuMonitorApp::PublishStatus() {
  const pipeline::PipelineSnapshot& s = pipeline_->snapshot();
  status_msg_.platoon_id(static_cast<std::uint32_t>(config_.platoon));
  status_msg_.tick(last_processed_tick_);
  status_msg_.t_s(s.t_s);
  status_msg_.desired_spacing_m(s.desired_gap_m);
  status_msg_.spacing_band_m(pipeline::kSpacingPlotBand_m);
  auto copy = [](const Eigen::VectorXd& v, std::vector<double>* out) {
    out->assign(v.data(), v.data() + v.size());
  };
  copy(s.spacing_m, &status_msg_.spacing_m());
  copy(s.residual, &status_msg_.residual());
  std::vector<std::string>& names = status_msg_.residual_name();
  names.clear();
  for (int v : pipeline_->channel_vehicle()) names.push_back(v >= 0 ? "r" + std::to_string(v) : "");
  copy(s.threshold, &status_msg_.threshold());
  std::vector<msg::VehicleStatus>& vs = status_msg_.vehicles();
  vs.resize(static_cast<std::size_t>(n_));
  for (int v = 0; v < n_; ++v) {
    const auto i = static_cast<std::size_t>(v);
    msg::VehicleStatus& x = vs[i];
    x.vehicle_id(static_cast<std::uint32_t>(v));
    double worst = 0.0;
    x.component_ratio().clear();
    if (i < s.component_ratio.size()) {
      for (double r : s.component_ratio[i]) {
        x.component_ratio().push_back(r);
        if (std::isfinite(r)) worst = std::max(worst, r);
      }
    }
    const bool flagged = i < s.component_flags.size() && s.component_flags[i] != 0;
    x.state(slots_[i].stale ? "STALE" : flagged ? "ERROR" : worst > 0.7 ? "WARN" : "OK");
  }
  status_msg_.frames(counters_.frames);
  status_msg_.incomplete_frames(counters_.incomplete_frames);
  status_msg_.late_samples(counters_.late);
  status_msg_.duplicate_samples(counters_.duplicate);
  status_msg_.unknown_samples(counters_.unknown);
  status_msg_.foreign_writer_samples(counters_.foreign_writer);
  status_msg_.invalid_samples(counters_.invalid);
  status_writer_->write(&status_msg_);
}

int RsuMonitorApp::Run() {
  spdlog::info("monitor of platoon {} ({} vehicles, {} ticks), run {}", config_.platoon, n_, ticks_,
               run_id_);
  const double cpu0 = CpuSeconds();
  auto next_status = Clock::now();
  while (!ShutdownRequested()) {
    waker_.WaitUntil(Clock::now() + std::chrono::milliseconds(10));
    const auto now = Clock::now();
    DrainTruth(now);
    DrainSamples(now);
    CheckSilence(now);
    EmitReadyFrames(now);
    if (now >= next_status && last_processed_tick_ >= 0) {
      PublishStatus();
      next_status = now + Seconds(config_.status_period_s);
    }
    if (config_.exit_at_end && last_emitted_ >= ticks_ - 1) break;
  }
  if (last_processed_tick_ >= 0) PublishStatus();
  alarm_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(config_.linger_s));
  const double cpu = CpuSeconds() - cpu0;
  const MonitorCounters& c = counters_;
  spdlog::info(
      "summary: frames={} incomplete={} samples={} late={} duplicate={} unknown={} "
      "foreign_writer={} invalid={} suppressed={} alarms={} cpu_s={:.3f} cpu_us_per_sample={:.1f}",
      c.frames, c.incomplete_frames, c.samples, c.late, c.duplicate, c.unknown, c.foreign_writer,
      c.invalid, c.suppressed_events, c.alarms_published, cpu,
      c.samples ? 1e6 * cpu / static_cast<double>(c.samples) : 0.0);
  return kExitOk;
}

}  // namespace fdi::services
