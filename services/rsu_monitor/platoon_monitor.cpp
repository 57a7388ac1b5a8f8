#include "platoon_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/common/error.hpp"
#include "fdi/pipeline/pipeline_state.hpp"
#include "fdi/services/alarm_id.hpp"
#include "fdi/services/conversions.hpp"
#include "fdi/services/steady_seconds.hpp"
#include "fdi/services/topics.hpp"

namespace fdi::services {

namespace {

// Ticks beyond the run by more than this are impossible (a corrupt or foreign sample).
constexpr std::int64_t kTickSlack = 1000000;

// A DDS time (seconds and nanoseconds since the epoch) in nanoseconds; 0 if invalid.
std::int64_t UnixNs(const eprosima::fastrtps::rtps::Time_t& t) {
  if (t.seconds() <= 0) return 0;  // invalid (−1) or unset
  return static_cast<std::int64_t>(t.seconds()) * 1000000000 + t.nanosec();
}

std::int64_t RealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The platoon clock now [Unix ns], or this host's realtime clock until it is known.
std::int64_t PlatoonNowNs(const PlatoonClock* clock) {
  return clock != nullptr && clock->synced() ? clock->NowNs() : RealtimeNs();
}

}  // namespace

PlatoonMonitor::PlatoonMonitor(const PlatoonMonitorOptions& o, const RunSelection& run,
                               const std::string& monitor_run, const DiscoveredWriters& writers,
                               prometheus::Registry& registry, Sinks sinks, std::string log_prefix)
    : platoon_(run.platoon),
      exit_at_end_(o.exit_at_end),
      detector_(o.detector),
      writers_(writers),
      sinks_(std::move(sinks)),
      prefix_(std::move(log_prefix)) {
  SelectedRun selected = LoadRun(run);
  scenario_ = std::move(selected.scenario);
  ticks_ = selected.ticks;
  if (!(o.frame_wait_s > 0) || !(o.liveness.silence_timeout_s > 0)) {
    throw InvalidArgument("--frame-wait and --silence-timeout must be > 0");
  }
  n_ = scenario_.sim.platoon.vehicles();
  period_s_ = scenario_.sim.period_s;
  pipeline_options_ = pipeline::OptionsFor(scenario_, o.detector);
  pipeline_ = std::make_unique<pipeline::FdiPipeline>(pipeline_options_);
  roadside_ = std::make_unique<RoadsideSource>(scenario_, o.replay, o.roadside_scan);
  if (!(o.max_frame_wait_s >= o.frame_wait_s)) {
    throw InvalidArgument("--max-frame-wait must be ≥ --frame-wait");
  }
  assembler_ = std::make_unique<FrameAssembler>(
      n_, roadside_->piece(), SteadySeconds(o.frame_wait_s), SteadySeconds(o.max_frame_wait_s));
  logged_frame_wait_s_ = o.frame_wait_s;
  if (!(o.gap_hold_s >= 0.0)) throw InvalidArgument("--gap-hold must be ≥ 0");
  // In double first: a long hold (up to 1e9 s) over a short period does not fit an int.
  const double hold_ticks = std::round(o.gap_hold_s / period_s_);
  bridge_ = std::make_unique<GapBridge>(
      n_,
      static_cast<int>(std::min(hold_ticks, static_cast<double>(std::numeric_limits<int>::max()))));
  liveness_ = std::make_unique<VehicleLiveness>(n_, o.liveness);
  clock_watch_ = std::make_unique<ClockWatch>(n_);
  schedule_ = std::make_unique<PlatoonSchedule>(period_s_);
  status_ =
      std::make_unique<FleetStatusBuilder>(platoon_, *pipeline_, monitor_run,
                                           std::chrono::duration_cast<std::chrono::milliseconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
  if (!(o.network_window_s > 0)) throw InvalidArgument("--network-window must be > 0");
  network_ = std::make_unique<NetworkStats>(n_, SteadySeconds(o.network_window_s));
  links_.resize(static_cast<std::size_t>(n_));
  metrics_ = std::make_unique<MonitorMetrics>(registry, n_, platoon_);
  for (int v = 0; v < n_; ++v) {
    sample_gate_.emplace_back(v, "samples", VehiclePartition(platoon_, v), writers_, *schedule_);
    truth_gate_.emplace_back(v, "truth", VehiclePartition(platoon_, v), writers_, *schedule_);
  }
  scan_gate_ = std::make_unique<PieceGate>(-1, "roadside scans", RoadsidePartition(platoon_),
                                           writers_, *schedule_);
  events_.reserve(64);
  publisher_ = std::make_unique<AlarmPublisher>(platoon_, monitor_run, [this](msg::Alarm& a) {
    sinks_.alarm(a);
    metrics_->AlarmPublished(a);
  });
}

void PlatoonMonitor::ReleaseLostWriter(const WriterOwnership::Handle& lost) {
  for (std::size_t v = 0; v < sample_gate_.size(); ++v) {
    if (sample_gate_[v].ReleaseParticipantOf(lost)) truth_gate_[v].ReleaseParticipantOf(lost);
  }
}

void PlatoonMonitor::OnStart(const msg::PlatoonStart& m) {
  // A flood of announcements is said a few times, not once each.
  const auto warn = [&](const std::string& line) {
    if (++schedule_warnings_ <= 5) Log(spdlog::level::warn, "{}", line);
  };
  const std::uint32_t who = m.vehicle_id();
  if (const auto why = PlatoonSchedule::WhyNotFollowable(m.epoch_unix_ms(), m.time_scale())) {
    warn(fmt::format("vehicle {} announces a schedule that cannot be followed ({}): ignored", who,
                     *why));
    return;
  }
  if (!schedule_->known()) {
    schedule_->Follow(m.epoch_unix_ms(), m.time_scale());
    Log(spdlog::level::info,
        "the platoon's tick 0 is at {} (Unix ms, announced by vehicle {}), time-scale {}: "
        "pieces more than {} s ahead of this schedule are refused",
        m.epoch_unix_ms(), who, m.time_scale(), kScheduleSkewS);
    if (m.ticks() != ticks_) {
      Log(spdlog::level::warn, "vehicle {} runs {} ticks, this monitor {}", who, m.ticks(), ticks_);
    }
  } else if (m.epoch_unix_ms() != schedule_->epoch_unix_ms() ||
             m.time_scale() != schedule_->time_scale()) {
    warn(fmt::format(
        "vehicle {} announces tick 0 at {} (time-scale {}), but this monitor follows tick 0 "
        "at {} (time-scale {}): ignored (two runs of one platoon id on this domain?)",
        who, m.epoch_unix_ms(), m.time_scale(), schedule_->epoch_unix_ms(),
        schedule_->time_scale()));
  }
}

void PlatoonMonitor::OnSample(const msg::SensorSample& m, const SampleInfo& info,
                              Clock::time_point now) {
  // A sample from a writer that may not speak for vehicle `id`: counted, never fused, and told
  // to the liveness (a duplicate source once the owner is heard too; `log_first` says why, at
  // the first sample of a claim).
  const auto reject_foreign = [&](std::int64_t id, const auto& log_first) {
    ++counters_.foreign_writer;
    if (liveness_->ForeignWriter(static_cast<int>(id), now)) log_first();
  };
  const std::int64_t id = m.vehicle_id();
  if (id >= n_) {
    ++counters_.unknown;
    if (liveness_->UnknownVehicle(id, &changes_)) {
      Log(spdlog::level::warn,
          "sample of vehicle {} which is not in the roster of {} vehicles: ignored", id, n_);
    }
    return;
  }
  // A motorway's: a vehicle of the roster beyond this RSU's range (an unknown id is told above).
  if (range_ && !range_->Reaches(static_cast<int>(id), static_cast<double>(m.tick()) * period_s_)) {
    ++counters_.out_of_range;
    return;
  }
  const auto v = static_cast<std::size_t>(id);
  // A writer outside the vehicle's partition speaks for another vehicle (under DDS Security:
  // another identity), a second writer for a vehicle whose owner talks: counted, never fused.
  // A writer ahead of the platoon's schedule never takes the vehicle.
  PieceGate& gate = sample_gate_[v];
  const PieceGate::Verdict verdict =
      gate.Admit(info.publication_handle, m.tick(), now_unix_ms_, now);
  const auto say = [&](spdlog::level::level_enum level) {
    Log(level, "{}", gate.Message(verdict, info.publication_handle, m.tick(), now_unix_ms_));
  };
  switch (verdict) {
    case PieceGate::Verdict::kOutsidePartition:
    case PieceGate::Verdict::kForeign:
      reject_foreign(id, [&] { say(spdlog::level::warn); });
      return;
    case PieceGate::Verdict::kUnscheduled:
      if (counters_.unscheduled++ == 0) say(spdlog::level::warn);
      return;
    case PieceGate::Verdict::kDisqualified:
      say(spdlog::level::warn);
      ++counters_.ahead;
      return;
    case PieceGate::Verdict::kAhead:
      ++counters_.ahead;
      return;
    case PieceGate::Verdict::kTakenOver:
      say(spdlog::level::info);
      break;
    case PieceGate::Verdict::kUse:
      break;
  }
  // The network's view of the owner's stream (kLatencyMethod): every sample that arrived,
  // invalid ones too (their numbers are not lost).
  const std::int64_t written_ns = UnixNs(info.source_timestamp);
  const double latency_s =
      written_ns > 0 ? 1e-9 * static_cast<double>(PlatoonNowNs(clock_) - written_ns) : std::nan("");
  SampleDelivery delivery;
  delivery.new_writer = verdict == PieceGate::Verdict::kTakenOver;
  delivery.lost =
      network_->Received(static_cast<int>(id), m.seq(), latency_s, delivery.new_writer, now);
  delivery.latency_s = latency_s;
  metrics_->ObserveLatency(static_cast<int>(id), latency_s);
  const std::int64_t tick = m.tick();
  if (tick < 0 || tick >= ticks_ + kTickSlack || !std::isfinite(m.t_s()) ||
      std::abs(m.t_s() - static_cast<double>(tick) * period_s_) > 0.5 * period_s_) {
    ++counters_.invalid;
    return;
  }
  if (!liveness_->heard(static_cast<int>(id))) {
    Log(spdlog::level::info, "vehicle {} heard from at tick {}", id, tick);
  }
  // The schedule is known here (the gate): how late the agent wrote this tick.
  if (written_ns > 0) delivery.written_late_s = schedule_->WrittenLateS(tick, written_ns);
  liveness_->Heard(static_cast<int>(id), tick, now, &changes_, delivery);
  switch (assembler_->AddSample(FromMessage(m), m.stamp_ns(), now)) {
    case FrameAssembler::Added::kAccepted:
      ++counters_.samples;
      network_->Accepted(static_cast<int>(id));
      break;
    case FrameAssembler::Added::kLate:
      ++counters_.late;
      network_->Late(static_cast<int>(id));
      break;
    case FrameAssembler::Added::kDuplicate:
      ++counters_.duplicate;
      network_->Duplicate(static_cast<int>(id));
      break;
  }
}

void PlatoonMonitor::OnTruth(const msg::VehicleTruth& t, const SampleInfo& info,
                             Clock::time_point now) {
  if (roadside_->piece() != RoadsidePiece::kVehicleTruth) return;
  const std::int64_t id = t.vehicle_id();
  if (id >= n_ || t.tick() < 0 || t.tick() >= ticks_ + kTickSlack) return;
  if (range_ && !range_->Reaches(static_cast<int>(id), static_cast<double>(t.tick()) * period_s_)) {
    ++counters_.out_of_range;
    return;
  }
  // Another vehicle's writer, a second one, one ahead of the schedule: its samples are
  // reported by OnSample; only the disqualification is said here.
  PieceGate& gate = truth_gate_[static_cast<std::size_t>(id)];
  const PieceGate::Verdict verdict =
      gate.Admit(info.publication_handle, t.tick(), now_unix_ms_, now);
  if (verdict == PieceGate::Verdict::kDisqualified) {
    Log(spdlog::level::warn, "{}",
        gate.Message(verdict, info.publication_handle, t.tick(), now_unix_ms_));
  }
  if (!PieceGate::Usable(verdict)) return;
  if (!std::isfinite(t.position_m())) return;
  assembler_->AddTruth(static_cast<int>(id), t.tick(), t.position_m(), now);
}

void PlatoonMonitor::OnScan(const msg::RoadsideScan& m, const SampleInfo& info,
                            Clock::time_point now) {
  if (roadside_->piece() != RoadsidePiece::kScan) return;
  const auto spacings = static_cast<std::size_t>(n_ - 1);
  if (m.tick() < 0 || m.tick() >= ticks_ + kTickSlack) return;
  if (range_ && !range_->ReachesAll(static_cast<double>(m.tick()) * period_s_)) {
    ++counters_.out_of_range;
    return;
  }
  const PieceGate::Verdict verdict =
      scan_gate_->Admit(info.publication_handle, m.tick(), now_unix_ms_, now);
  if (verdict == PieceGate::Verdict::kDisqualified) {
    Log(spdlog::level::warn, "{}",
        scan_gate_->Message(verdict, info.publication_handle, m.tick(), now_unix_ms_));
  }
  if (!PieceGate::Usable(verdict)) return;
  if (m.gap_m().size() != spacings) {
    ++counters_.invalid;
    if (!scan_size_logged_) {
      Log(spdlog::level::warn,
          "a roadside scan of {} spacings for a platoon of {} vehicles: ignored", m.gap_m().size(),
          n_);
      scan_size_logged_ = true;
    }
    return;
  }
  assembler_->AddScan(m.tick(), m.gap_m(), now);
}

void PlatoonMonitor::PublishCommunication() {
  const double t = static_cast<double>(std::max<std::int64_t>(last_processed_tick_, 0)) * period_s_;
  for (decision::FdiEvent& e : changes_) {
    e.t_s = t;
    if (publishing_) publisher_->PublishCommunication(e);
  }
  changes_.clear();
}

void PlatoonMonitor::ProcessFrame(const PendingFrame& p, Clock::time_point now) {
  const bool complete = FillSamples(p, period_s_, &frame_);
  network_->Frame(complete, now);
  if (reception_) reception_->Add(p.have);
  roadside_->Measure(p, &frame_);
  bridge_->Bridge(p, assembler_->roadside(), &frame_);
  ++counters_.frames;
  if (p.nothing_arrived && empty_since_tick_ < 0) empty_since_tick_ = p.tick;
  if (!p.nothing_arrived && empty_since_tick_ >= 0) {
    Log(spdlog::level::warn,
        "ticks {}..{} ({}): no sample or truth of any vehicle arrived (lost, or a stall beyond "
        "the readers' history); processed as missing data",
        empty_since_tick_, p.tick - 1, p.tick - empty_since_tick_);
    empty_since_tick_ = -1;
  }
  if (!complete) {
    ++counters_.incomplete_frames;
    // A frame of which nothing arrived is said once per gap, above.
    if (!p.nothing_arrived &&
        (counters_.incomplete_frames <= 5 || spdlog::should_log(spdlog::level::debug))) {
      Log(spdlog::level::info, "frame {} assembled without vehicle(s){}", p.tick, p.MissingList());
    }
  }
  // A vehicle silent, or missing from this frame beyond what the bridge holds (its sample, or
  // in simulation its truth), has absent data: the alarms beside it are suppressed.
  ready_.absent.resize(static_cast<std::size_t>(n_));
  for (int v = 0; v < n_; ++v) {
    ready_.absent[static_cast<std::size_t>(v)] = liveness_->stale(v) || bridge_->absent(v);
  }
  ready_.newest_stamp_ns = p.newest_stamp_ns;
  std::swap(ready_.frame, frame_);
  if (publishing_) {
    StepPipeline(ready_);
  } else {
    kept_.push_back(ready_);
    const auto keep = static_cast<std::size_t>(std::ceil(kKeptFramesS / period_s_));
    while (kept_.size() > keep) kept_.pop_front();
  }
  std::swap(ready_.frame, frame_);
}

void PlatoonMonitor::StepPipeline(const ReadyFrame& f) {
  events_.clear();
  try {
    pipeline_->Step(f.frame, &events_);
  } catch (const std::exception& e) {
    Log(spdlog::level::err, "pipeline refused frame {}: {}", f.frame.tick, e.what());
    return;
  }
  last_processed_tick_ = f.frame.tick;
  auto absent = [&](int v) { return v >= 0 && v < n_ && f.absent[static_cast<std::size_t>(v)]; };
  for (const decision::FdiEvent& e : events_) {
    publisher_->PublishEvent(e, absent, f.newest_stamp_ns);
  }
  publisher_->PublishDeferred(absent, f.newest_stamp_ns);
}

bool PlatoonMonitor::LastTicksLost() const {
  if (!schedule_->known()) return false;
  const auto grace_ms = static_cast<std::int64_t>(kEndGraceS * 1000.0);
  if (schedule_->DueTick(now_unix_ms_ - grace_ms) < ticks_ - 1) return false;
  for (int v = 0; v < n_; ++v) {
    if (!liveness_->stale(v)) return false;
  }
  return true;
}

void PlatoonMonitor::Step(Clock::time_point now) {
  liveness_->Check(now, &changes_);
  PublishCommunication();
  if (!HearsAll()) {
    hearing_since_t_s_ = std::nan("");
  } else if (std::isnan(hearing_since_t_s_)) {
    hearing_since_t_s_ = static_cast<double>(liveness_->max_tick_seen()) * period_s_;
  }
  if (exit_at_end_ && !end_lost_ && assembler_->last_released() < ticks_ - 1) {
    if (!LastTicksLost()) {
      all_silent_since_.reset();
    } else if (!all_silent_since_) {
      all_silent_since_ = now;
    } else if (now - *all_silent_since_ >= SteadySeconds(kEndGraceS)) {
      end_lost_ = true;
      Log(publishing_ ? spdlog::level::warn : spdlog::level::info,
          "ticks {}..{} of the run never arrived: its last tick was due more than {:.0f} s ago "
          "and every vehicle has been silent since; the run ends without them",
          assembler_->last_released() + 1, ticks_ - 1, kEndGraceS);
    }
  }
  const auto not_expected = [&](int v) { return liveness_->stale(v); };
  while (assembler_->PopReady(now, not_expected, &released_)) ProcessFrame(released_, now);
  // Say when the frame wait adapted (by a fifth or more) to what the network does.
  const double wait_s = std::chrono::duration<double>(assembler_->frame_wait()).count();
  if (std::abs(wait_s - logged_frame_wait_s_) > 0.2 * logged_frame_wait_s_) {
    Log(spdlog::level::info,
        "frame wait {:.3f} s → {:.3f} s (1.5 × the latest pieces' lag behind the first of their "
        "frame)",
        logged_frame_wait_s_, wait_s);
    logged_frame_wait_s_ = wait_s;
  }
}

std::optional<PlatoonMonitor::Clock::time_point> PlatoonMonitor::NextDeadline(
    Clock::time_point now) const {
  const std::optional<Clock::time_point> frame = assembler_->NextDeadline();
  const std::optional<Clock::time_point> silence = liveness_->NextDeadline(now);
  if (frame && silence) return std::min(*frame, *silence);
  return frame ? frame : silence;
}

void PlatoonMonitor::SetClocks(const ClockView& clocks) {
  status_->SetClocks(clocks);
  metrics_->ObserveClocks(clocks);
  clocks_ = clocks;
  const std::size_t before = changes_.size();
  clock_watch_->Observe(clocks.peers, 0.0, Clock::now(), &changes_);
  for (std::size_t k = before; k < changes_.size(); ++k) {
    clock_faults_ += changes_[k].type == decision::EventType::kClockFault;
  }
  PublishCommunication();
}

void PlatoonMonitor::PublishStatus(Clock::time_point now, const MonitorMatches& matches,
                                   bool run_ended) {
  UpdateCounts(now, matches);
  // Before the first frame there is no status, but the metrics (DDS matches above all: is
  // anyone heard?) are kept current. An RSU not responsible for the platoon publishes none.
  if (last_processed_tick_ < 0 || !publishing_) return;
  msg::FleetStatus& s = status_->Build(
      last_processed_tick_, [&](int v) { return liveness_->stale(v); }, counters_, links_,
      network_->Frames(now), network_->window_s());
  s.run_ended(run_ended);
  sinks_.status(s);
  last_status_unix_ns_ = PlatoonNowNs(clock_);
  if (handover_status_unix_ns_ != 0) {
    Log(spdlog::level::info,
        "monitoring gap at the handover from {}: {:.1f} ms between its last status and this "
        "RSU's first (platoon clock)",
        handover_from_,
        1e-6 * static_cast<double>(last_status_unix_ns_ - handover_status_unix_ns_));
    handover_status_unix_ns_ = 0;
  }
}

void PlatoonMonitor::UpdateCounts(Clock::time_point now, const MonitorMatches& matches) {
  counters_.alarms_published = publisher_->published();
  counters_.suppressed_events = publisher_->suppressed();
  counters_.bridged_samples = bridge_->bridged_samples();
  for (int v = 0; v < n_; ++v) links_[static_cast<std::size_t>(v)] = network_->Link(v, now);
  metrics_->Update(counters_, links_, matches,
                   std::chrono::duration<double>(assembler_->frame_wait()).count());
}

void PlatoonMonitor::LogSummary(double cpu_s, std::uint64_t samples) const {
  const MonitorCounters& c = counters_;
  std::uint64_t lost = 0, restarts = 0;
  for (const LinkStats& l : links_) {
    lost += l.lost;
    restarts += l.restarts;
  }
  Log(spdlog::level::info,
      "summary: frames={} incomplete={} empty={} skipped_ticks={} samples={} late={} "
      "duplicate={} unknown={} foreign_writer={} invalid={} ahead={} unscheduled={} bridged={} "
      "suppressed={} alarms={} lost={} seq_restarts={} cpu_s={:.3f} cpu_us_per_sample={:.1f}",
      c.frames, c.incomplete_frames, assembler_->filled_ticks(), assembler_->skipped_ticks(),
      c.samples, c.late, c.duplicate, c.unknown, c.foreign_writer, c.invalid, c.ahead,
      c.unscheduled, c.bridged_samples, c.suppressed_events, c.alarms_published, lost, restarts,
      cpu_s, samples ? 1e6 * cpu_s / static_cast<double>(samples) : 0.0);
  if (range_) {
    Log(spdlog::level::info, "motorway: {} pieces out of {}'s range (its radio's, emulated)",
        c.out_of_range, rsu_);
  }
  // What ended each silence (communication_restored's cause), when any ended.
  std::string silences;
  for (int c = 0; c < kSilenceCauses; ++c) {
    const auto cause = static_cast<SilenceCause>(c);
    if (const std::uint64_t k = liveness_->silences(cause)) {
      silences += fmt::format(" {}={}", SilenceCauseName(cause), k);
    }
  }
  if (!silences.empty()) Log(spdlog::level::info, "silences ended by cause:{}", silences);
  // Each vehicle's stream over the last window (one line each: the figures FleetStatus had).
  for (int v = 0; v < n_; ++v) {
    const LinkStats& l = links_[static_cast<std::size_t>(v)];
    Log(spdlog::level::info,
        "network: vehicle {} received={} lost={} late={} duplicate={} restarts={} | last {:.0f} "
        "s: loss={:.2f}% latency p50={:.3f} ms p99={:.3f} ms (one-way, in the platoon "
        "clock)",
        v, l.samples, l.lost, l.late, l.duplicate, l.restarts, network_->window_s(), l.loss_pct,
        l.latency_p50_ms, l.latency_p99_ms);
  }
  // Each host clock against the platoon clock, as last answered.
  std::string hosts;
  for (const PeerClock& c : clocks_.peers) {
    hosts += fmt::format(" vehicle {} {:+.3f} ms (±{:.3f}, round trip {:.3f}, stratum {});",
                         c.vehicle, 1e-6 * c.host_offset_ns, 1e-6 * c.uncertainty_ns,
                         1e-6 * c.round_trip_ns, c.stratum);
  }
  Log(spdlog::level::info,
      "clocks: the monitor's host {:+.3f} ms (±{:.3f}) off the platoon clock;{} clock faults {}",
      1e-6 * clocks_.host_offset_ns, 1e-6 * clocks_.uncertainty_ns,
      hosts.empty() ? std::string(" no agent answered;") : hosts, clock_faults_);
}

void PlatoonMonitor::JoinMotorway(const std::string& rsu,
                                  std::optional<motorway::RadioRange> range) {
  rsu_ = rsu;
  range_ = std::move(range);
  reception_.emplace(n_, std::max<std::size_t>(1, std::lround(kHearingWindowS / period_s_)),
                     kHearingFraction, kHearingLostFraction);
  publishing_ = false;
  publisher_->SetRsu(rsu);
  status_->SetRsu(rsu);
}

double PlatoonMonitor::platoon_t_s() const {
  if (!schedule_->known()) return std::nan("");
  return static_cast<double>(schedule_->DueTick(now_unix_ms_)) * period_s_;
}

bool PlatoonMonitor::HearsAll() const {
  for (int v = 0; v < n_; ++v) {
    if (!liveness_->heard(v) || liveness_->stale(v)) return false;
  }
  return !reception_ || reception_->AllGood();
}

std::size_t PlatoonMonitor::RunKeptFrames() {
  std::size_t run = 0;
  // A tick no frame was kept of (a coverage gap since the state's tick): nothing arrived.
  const auto n = static_cast<std::size_t>(n_);
  PendingFrame nothing;
  nothing.samples.resize(n);
  nothing.have.assign(n, 0);
  nothing.position_m.assign(n, std::nan(""));
  nothing.have_truth.assign(n, 0);
  nothing.nothing_arrived = true;
  ReadyFrame missing;
  missing.absent.assign(n, 1);
  for (const ReadyFrame& f : kept_) {
    if (f.frame.tick <= last_processed_tick_) continue;
    for (std::int64_t k = last_processed_tick_ + 1; last_processed_tick_ >= 0 && k < f.frame.tick;
         ++k) {
      nothing.tick = k;
      FillSamples(nothing, period_s_, &missing.frame);
      missing.frame.roadside_gap_m.assign(n - 1, std::nan(""));
      StepPipeline(missing);
      ++run;
    }
    StepPipeline(f);
    ++run;
  }
  kept_.clear();
  return run;
}

void PlatoonMonitor::Claim(const std::string& monitor_run) {
  *pipeline_ = pipeline::FdiPipeline(pipeline_options_);
  publisher_->Restart(monitor_run);
  status_->SetRun(monitor_run);
  last_processed_tick_ = -1;
  publishing_ = true;
  const std::size_t run = RunKeptFrames();
  Log(spdlog::level::info,
      "{} is responsible for the platoon: monitoring run {} from its {} kept frame(s) on "
      "(warm-up from the first)",
      rsu_, monitor_run, run);
}

PlatoonHandoverState PlatoonMonitor::HandOver() {
  PlatoonHandoverState s;
  s.tick = last_processed_tick_;
  s.vehicles = n_;
  s.pipeline = pipeline::SavePipelineState(*pipeline_);
  s.alarms = publisher_->ExportState();
  publishing_ = false;
  return s;
}

void PlatoonMonitor::Resume() {
  publishing_ = true;
  const std::size_t run = RunKeptFrames();
  Log(spdlog::level::warn,
      "the handover of the platoon was not taken up: {} continues its monitoring ({} kept "
      "frame(s) run)",
      rsu_, run);
}

void PlatoonMonitor::Yield() {
  publishing_ = false;
  Log(spdlog::level::warn, "another RSU is responsible for the platoon: {} stops publishing", rsu_);
}

void PlatoonMonitor::Adopt(const PlatoonHandoverState& state, const std::string& monitor_run,
                           const std::string& from_rsu, std::int64_t sender_last_status_unix_ns) {
  if (state.vehicles != n_) {
    throw InvalidArgument("a handover state of " + std::to_string(state.vehicles) +
                          " vehicles for a platoon of " + std::to_string(n_));
  }
  pipeline::RestorePipelineState(state.pipeline, pipeline_.get());
  publisher_->ImportState(state.alarms, monitor_run);
  status_->SetRun(monitor_run);
  last_processed_tick_ = state.tick;
  publishing_ = true;
  const double t_s = static_cast<double>(state.tick + 1) * period_s_;
  const std::int64_t first_kept = kept_.empty() ? -1 : kept_.front().frame.tick;
  const std::size_t run = RunKeptFrames();
  publisher_->PublishHandover(
      from_rsu, t_s,
      fmt::format("monitoring handed over from {} to {} after frame {} (t = {:.2f} s): its state "
                  "of {} bytes restored, {} frame(s) run since (kept from tick {})",
                  from_rsu, rsu_, state.tick, static_cast<double>(state.tick) * period_s_,
                  state.pipeline.size(), run, first_kept));
  // A coverage gap before: the vehicles lost under the former RSU are heard here.
  for (int v = 0; v < n_; ++v) {
    decision::FdiEvent e = decision::CommunicationChange(
        static_cast<double>(std::max<std::int64_t>(last_processed_tick_, 0)) * period_s_,
        decision::EventType::kCommunicationRestored, v,
        "vehicle " + std::to_string(v) + " heard again, by " + rsu_ + " (after a coverage gap)");
    if (!liveness_->stale(v) && publisher_->active(AlarmIdOf(platoon_, e))) {
      publisher_->PublishCommunication(e);
    }
  }
  handover_status_unix_ns_ = sender_last_status_unix_ns;
  handover_from_ = from_rsu;
}

}  // namespace fdi::services
