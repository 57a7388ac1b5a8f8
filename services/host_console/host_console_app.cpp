#include "host_console_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>

#include "fdi/services/conversions.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "web_json.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

// The loop's period when nothing wakes it.
constexpr auto kLoopPeriod = std::chrono::milliseconds(100);

}  // namespace

HostConsoleApp::HostConsoleApp(HostConsoleConfig config)
    : config_(std::move(config)),
      store_(config_.db),
      view_(stdout, isatty(STDOUT_FILENO) != 0, config_.quiet) {
  board_.Load(store_);
  // The web console first: its options and files (TLS, accounts) are checked before DDS starts.
  // Its acknowledgements wait for Run(), which takes them.
  if (config_.web) {
    WebHubOptions hub;
    hub.status_rate_hz = config_.web_status_rate_hz;
    hub.default_platoon = config_.platoon;
    hub.db = config_.db;
    hub.wake_console = [this] { waker_.Notify(); };
    hub_ = std::make_unique<WebHub>(hub);
    hub_->SetBoard(board_);
    config_.http.db = config_.db;
    web_ = std::make_unique<WebServer>(config_.http, hub_.get());
    spdlog::info("web console: {}{}", web_->url(),
                 web_->login_required() ? " (login required)" : "");
  }
  metrics_endpoint_ = std::make_unique<MetricsEndpoint>(config_.metrics);
  metrics_ = std::make_unique<ConsoleMetrics>(metrics_endpoint_->registry());
  if (metrics_endpoint_->serving()) spdlog::info("metrics: {}", metrics_endpoint_->url());
  config_.node.name = "host_console";
  node_ = std::make_unique<DdsNode>(config_.node);
  alarm_reader_ = node_->CreateReader(node_->topic<msg::AlarmPubSubType>(kAlarmTopic),
                                      AlarmReaderQos(), &alarm_events_);
  status_reader_ = node_->CreateReader(node_->topic<msg::FleetStatusPubSubType>(kFleetStatusTopic),
                                       FleetStatusReaderQos(), &status_events_);
  ack_reader_ = node_->CreateReader(node_->topic<msg::AlarmAckPubSubType>(kAlarmAckTopic),
                                    AlarmAckReaderQos(), &ack_events_);
  ack_writer_ = node_->CreateWriter(node_->topic<msg::AlarmAckPubSubType>(kAlarmAckTopic),
                                    AlarmAckWriterQos());
  ClockService::Options clock_options;
  clock_options.requester =
      "host_console." + std::to_string(getpid()) + "." + std::to_string(UnixMs() % 1000000);
  clock_service_ = std::make_unique<ClockService>(*node_, clock_listeners_, clock_options,
                                                  std::map<int, PlatoonClock*>{});
}

ConsoleClock HostConsoleApp::ClockOf(std::uint32_t platoon) {
  auto& clock = clocks_[platoon];
  if (!clock) {
    clock = std::make_unique<PlatoonClock>();
    clock_service_->Follow(static_cast<int>(platoon), clock.get());
  }
  ConsoleClock c;
  if (clock->synced()) {
    c.offset_ms = 1e-6 * clock->HostOffsetNs();
    c.uncertainty_ms = 1e-6 * clock->uncertainty_ns();
    if (clocks_told_.insert(platoon).second) {
      spdlog::info(
          "platoon {} clock: this console's host clock is {:+.3f} ms off it (±{:.3f} ms); the "
          "history's times are this host's",
          platoon, c.offset_ms, c.uncertainty_ms);
    }
  }
  return c;
}

template <class Call>
auto HostConsoleApp::Write(Call&& call) -> decltype(call()) {
  try {
    return call();
  } catch (const StoreError&) {
    for (const HistoryWriter::Write& w : writer_.held()) {
      if (w.change) {
        spdlog::error("not stored in {}: {}", store_.path(),
                      ChangeJsonLine({0, *w.change, w.received_unix_ms, false}));
      } else {
        spdlog::error("not stored in {}: acknowledgement of {} by {} at {} (Unix ms)",
                      store_.path(), w.ack.alarm_id, w.ack.operator_name, w.ack.unix_ms);
      }
    }
    throw;
  }
}

void HostConsoleApp::ShowStored(const std::vector<StoredChange>& stored) {
  for (const StoredChange& c : stored) {
    metrics_->AlarmStored();
    ++stored_;
    bool new_run = false;
    const BoardEntry* entry = board_.Apply(c, &new_run);
    if (hub_) {
      if (new_run) hub_->SetBoard(board_);
      if (entry) hub_->UpdateAlarm(*entry);
    }
    view_.PrintEvent(DescribeChange(c.alarm));
  }
}

void HostConsoleApp::FollowRun(std::uint32_t platoon, const std::string& run, double t_s) {
  std::vector<msg::Alarm> closing = board_.BeginRun(platoon, run, t_s);
  if (closing.empty()) return;
  spdlog::warn("{}", closing.front().message());
  if (hub_) hub_->SetBoard(board_);  // the old run's cleared and acknowledged alarms are gone
  const std::int64_t ms = UnixMs();
  for (const msg::Alarm& a : closing) ShowStored(Write([&] { return writer_.AddChange(a, ms); }));
}

void HostConsoleApp::DrainAlarms() {
  msg::Alarm a;
  SampleInfo info;
  while (alarm_reader_->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ++received_;
    FollowRun(a.platoon_id(), a.monitor_run(), a.t_s());
    metrics_->AlarmReceived(a, /*stored=*/false);  // counted as stored once it is
    // A redelivered change (already stored and shown) is not among those stored now.
    ShowStored(Write([&] { return writer_.AddChange(a, UnixMs()); }));
  }
  // What a lock on the history held, once it lets go.
  ShowStored(Write([&] { return writer_.Flush(); }));
}

void HostConsoleApp::DrainStatus() {
  SampleInfo info;
  msg::FleetStatus s;
  while (status_reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    FollowRun(s.platoon_id(), s.monitor_run(), s.t_s());
    PlatoonMonitorSeen& seen = monitors_seen_[s.platoon_id()];
    if (seen.silent) {
      spdlog::info("platoon {}: its monitor is heard again (run {})", s.platoon_id(),
                   s.monitor_run());
    }
    seen = {Clock::now(), s.monitor_run(), s.run_ended(), false};
    if (s.run_ended()) {
      spdlog::info("platoon {}: its monitor ended run {} at t = {:.2f} s", s.platoon_id(),
                   s.monitor_run(), s.t_s());
    }
    metrics_->StatusReceived();
    // The web console has every platoon (its fleet list); the terminal's status line shows one
    // (a monitor of a fleet publishes one status per platoon).
    const ConsoleClock clock = ClockOf(s.platoon_id());
    if (hub_) hub_->UpdateStatus(s, UnixMs(), Clock::now(), clock);
    if (!shown_platoon_) shown_platoon_ = config_.platoon.value_or(s.platoon_id());
    if (s.platoon_id() != *shown_platoon_) {
      if (other_platoons_.insert(s.platoon_id()).second) {
        spdlog::info(
            "statuses of platoon {} arrive too: this console's status line shows platoon {} "
            "(--platoon), the web page lists every platoon; the alarms of every platoon are "
            "stored and on the board",
            s.platoon_id(), *shown_platoon_);
      }
      continue;
    }
    status_ = s;
    have_status_ = true;
    status_received_ = Clock::now();
  }
  CheckMonitorsSeen(Clock::now());
  if (hub_) hub_->CheckMonitor(Clock::now());
}

void HostConsoleApp::CheckMonitorsSeen(Clock::time_point now) {
  for (auto& [platoon, seen] : monitors_seen_) {
    if (seen.ended || seen.silent) continue;
    const double age = std::chrono::duration<double>(now - seen.last).count();
    if (age <= kMonitorSilentAfter_s) continue;
    seen.silent = true;
    spdlog::warn(
        "platoon {}: no status from its monitor for {:.1f} s (run {}, which did not say it "
        "ended): the monitor stopped or is cut off",
        platoon, age, seen.run);
  }
}

bool HostConsoleApp::ApplyAck(const StoredAck& ack) {
  const std::optional<bool> stored = Write([&] { return writer_.AddAck(ack); });
  // Changes held before it and stored with it go on the board first: its activation.
  ShowStored(Write([&] { return writer_.Flush(); }));
  const BoardEntry* entry = board_.Acknowledge(ack);
  if (entry && hub_) hub_->UpdateAlarm(*entry);
  // Held (the file locked): new if the board did not have it.
  return stored.value_or(entry != nullptr);
}

void HostConsoleApp::DrainAcks() {
  SampleInfo info;
  msg::AlarmAck k;
  while (ack_reader_->take_next_sample(&k, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    // Our own web acknowledgements come back here too: stored already, so not printed twice.
    if (ApplyAck({k.alarm_id(), k.operator_name(), k.unix_ms()})) {
      view_.PrintEvent(DescribeAck(k.alarm_id(), k.operator_name(), /*web=*/false));
    }
  }
}

void HostConsoleApp::DrainWebAcks() {
  if (!hub_) return;
  for (AckRequest& r : hub_->TakeAckRequests()) {
    const BoardEntry* entry = board_.Find(r.alarm_id);
    if (entry == nullptr) {
      r.reply.set_value({404, ErrorJson(404, "no alarm " + r.alarm_id + " on the board")});
      continue;
    }
    if (!entry->acknowledged()) {
      const StoredAck ack{r.alarm_id, r.operator_name, UnixMs()};
      ApplyAck(ack);
      msg::AlarmAck k = ToMessage(ack);
      ack_writer_->write(&k);
      view_.PrintEvent(DescribeAck(ack.alarm_id, ack.operator_name, /*web=*/true));
    }
    r.reply.set_value({200, AlarmEntryJson(*board_.Find(r.alarm_id))});
  }
}

void HostConsoleApp::PrintStatus(bool final_line) {
  if (!have_status_) return;
  const double age = std::chrono::duration<double>(Clock::now() - status_received_).count();
  view_.PrintStatus(StatusLine(status_, age, stored_), final_line);
}

int HostConsoleApp::Run() {
  const double every = config_.status_every_s.value_or(view_.tty() ? 1.0 : 5.0);
  spdlog::info("host console: history in {} ({} changes stored)", config_.db, store_.Count());
  const auto start = Clock::now();
  auto next_status = start + std::chrono::milliseconds(500);
  int matched = 0;
  while (!ShutdownRequested()) {
    waker_.WaitUntil(Clock::now() + kLoopPeriod);
    if (MatchedWriters(alarm_reader_) != matched) {
      matched = MatchedWriters(alarm_reader_);
      spdlog::info("host console: {} alarm writer(s) matched", matched);
    }
    metrics_->Matches({matched, MatchedWriters(status_reader_), MatchedWriters(ack_reader_),
                       MatchedReaders(ack_writer_)});
    DrainAlarms();
    DrainAcks();
    DrainWebAcks();
    DrainStatus();
    const auto now = Clock::now();
    if (now >= next_status) {
      PrintStatus(false);
      next_status =
          now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(every));
    }
    if (config_.exit_after_s &&
        now - start > std::chrono::duration<double>(*config_.exit_after_s)) {
      break;
    }
  }
  DrainAlarms();
  // Held writes get the whole busy timeout once more; still locked, the console says which
  // were not stored and exits 1.
  ShowStored(Write([&] { return writer_.Finish(); }));
  if (view_.tty()) PrintStatus(true);
  spdlog::info("host console: {} changes received, {} new stored", received_, stored_);
  return kExitOk;
}

}  // namespace fdi::services
