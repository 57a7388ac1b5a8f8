#include "web_hub.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "fdi/services/runtime.hpp"
#include "web_json.hpp"

namespace fdi::services {

std::string SseFrame(const std::string& event, const std::string& json) {
  return "event: " + event + "\ndata: " + json + "\n\n";
}

EventStream::Next EventStream::Wait(std::string* frame, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || !frames_.empty(); });
  if (!frames_.empty()) {
    *frame = std::move(frames_.front());
    frames_.pop_front();
    return Next::kFrame;
  }
  return closed_ ? Next::kClosed : Next::kIdle;
}

void EventStream::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

void EventStream::Push(const std::string& frame, std::size_t backlog) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    if (frames_.size() >= backlog) {
      // Too slow a reader: end its stream rather than drop events; its page reconnects and
      // starts again from a snapshot.
      frames_.clear();
      closed_ = true;
    } else {
      frames_.push_back(frame);
    }
  }
  cv_.notify_all();
}

WebHub::WebHub(WebHubOptions options) : options_(std::move(options)), started_unix_ms_(UnixMs()) {}

void WebHub::BroadcastLocked(const std::string& frame) {
  streams_.erase(std::remove_if(streams_.begin(), streams_.end(),
                                [&](const std::weak_ptr<EventStream>& w) {
                                  std::shared_ptr<EventStream> s = w.lock();
                                  if (!s) return true;
                                  s->Push(frame, options_.stream_backlog);
                                  return false;
                                }),
                 streams_.end());
}

namespace {

// SeverityName's words, least urgent first: an alarm's rank is its index + 1 (0: none).
constexpr const char* kSeverities[] = {"low", "medium", "high", "critical"};

int SeverityRank(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == kSeverities[k]) return k + 1;
  return 0;
}

const char* SeverityOfRank(int rank) {
  return rank >= 1 && rank <= 4 ? kSeverities[rank - 1] : nullptr;
}

}  // namespace

WebHub::AlarmFacts WebHub::FactsOf(const BoardEntry& entry) {
  const IsaState st = entry.state();
  return {entry.latest.alarm.platoon_id(), entry.active(),
          st == IsaState::kUnacknowledged || st == IsaState::kClearedUnacknowledged,
          st == IsaState::kCleared, SeverityRank(SeverityName(entry.latest.alarm))};
}

std::optional<std::uint32_t> WebHub::DefaultPlatoonLocked() const {
  return options_.default_platoon ? options_.default_platoon : first_heard_;
}

void WebHub::SendToFollowersLocked(std::uint32_t platoon, const std::string& frame) {
  const std::optional<std::uint32_t> fallback = DefaultPlatoonLocked();
  for (const std::weak_ptr<EventStream>& w : streams_) {
    std::shared_ptr<EventStream> s = w.lock();
    if (!s) continue;
    const std::optional<std::uint32_t> followed = s->platoon_ ? s->platoon_ : fallback;
    if (followed == platoon) {
      s->Push(frame, options_.stream_backlog);
    }
  }
}

void WebHub::BroadcastSnapshotsLocked() {
  // One snapshot per platoon followed, not one per stream.
  std::map<std::optional<std::uint32_t>, std::string> snapshots;
  for (const std::weak_ptr<EventStream>& w : streams_) {
    std::shared_ptr<EventStream> s = w.lock();
    if (!s) continue;
    auto it = snapshots.find(s->platoon_);
    if (it == snapshots.end()) {
      it = snapshots.emplace(s->platoon_, SseFrame("snapshot", StateJsonLocked(s->platoon_))).first;
    }
    s->Push(it->second, options_.stream_backlog);
  }
}

void WebHub::SetBoard(const AlarmBoard& board) {
  std::lock_guard<std::mutex> lock(mutex_);
  alarms_.clear();
  alarm_facts_.clear();
  for (const auto& [id, entry] : board.entries()) {
    alarms_[id] = AlarmEntryJson(entry);
    alarm_facts_[id] = FactsOf(entry);
  }
  BroadcastSnapshotsLocked();
}

void WebHub::UpdateAlarm(const BoardEntry& entry) {
  std::string json = AlarmEntryJson(entry);
  std::lock_guard<std::mutex> lock(mutex_);
  BroadcastLocked(SseFrame("alarm", json));
  const std::string& id = entry.latest.alarm.alarm_id();
  alarms_[id] = std::move(json);
  alarm_facts_[id] = FactsOf(entry);
}

void WebHub::UpdateStatus(const msg::FleetStatus& status, std::int64_t received_unix_ms,
                          Clock::time_point now, const ConsoleClock& console) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint32_t platoon = status.platoon_id();
  const bool new_default = !first_heard_ && !options_.default_platoon;
  if (!first_heard_) first_heard_ = platoon;
  PlatoonFeed& feed = feeds_[platoon];
  feed.last_status = now;
  if (new_default) BroadcastSnapshotsLocked();  // the streams without a platoon follow this one
  const auto period = std::chrono::duration<double>(1.0 / options_.status_rate_hz);
  if (!feed.last_sent || now - *feed.last_sent >= period) {  // decimated: ≤ rate Hz a platoon
    feed.last_sent = now;
    feed.status = StatusPointJson(status, received_unix_ms, StatusDetail::kFull, console);
    feed.summary = PlatoonSummaryJson(status);
    const double t = status.t_s();
    if (!feed.trend.empty() && t < feed.trend.back().first) feed.trend.clear();  // a new run
    feed.trend.emplace_back(t, StatusPointJson(status, received_unix_ms, StatusDetail::kPlotted));
    while (!feed.trend.empty() && t - feed.trend.front().first > options_.trend_s) {
      feed.trend.pop_front();
    }
    SendToFollowersLocked(platoon, SseFrame("status", feed.status));
  }
  const bool heard_again = !feed.monitor_live;
  if (heard_again) {
    feed.monitor_live = true;
    SendToFollowersLocked(platoon, SseFrame("monitor", R"({"live":true,"age_s":0})"));
  }
  MaybeSendFleetLocked(now, heard_again);
}

void WebHub::MaybeSendFleetLocked(Clock::time_point now, bool at_once) {
  const auto period = std::chrono::duration<double>(1.0 / options_.fleet_rate_hz);
  if (!at_once && fleet_sent_ && now - *fleet_sent_ < period) return;
  fleet_sent_ = now;
  BroadcastLocked(SseFrame("fleet", FleetJsonLocked()));
}

void WebHub::CheckMonitor(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool changed = false;
  for (auto& [platoon, feed] : feeds_) {
    if (!feed.monitor_live || !feed.last_status) continue;
    const double age = std::chrono::duration<double>(now - *feed.last_status).count();
    if (age <= options_.monitor_timeout_s) continue;
    feed.monitor_live = false;
    changed = true;
    SendToFollowersLocked(
        platoon, SseFrame("monitor", nlohmann::json{{"live", false}, {"age_s", age}}.dump()));
  }
  if (changed) MaybeSendFleetLocked(now, true);
}

std::vector<AckRequest> WebHub::TakeAckRequests() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<AckRequest> out;
  out.swap(acks_);
  return out;
}

std::string WebHub::StateJson(std::optional<std::uint32_t> platoon) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return StateJsonLocked(platoon);
}

std::string WebHub::FleetJson() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return FleetJsonLocked();
}

std::string WebHub::FleetJsonLocked() const {
  struct Counts {
    int active = 0, unacknowledged = 0, attention = 0, worst = 0;
  };
  std::map<std::uint32_t, Counts> counts;
  for (const auto& [id, f] : alarm_facts_) {
    Counts& c = counts[f.platoon];
    c.active += f.active;
    c.unacknowledged += f.unacknowledged;
    if (!f.cleared) {
      ++c.attention;
      c.worst = std::max(c.worst, f.severity);
    }
  }
  std::set<std::uint32_t> platoons;
  for (const auto& [p, feed] : feeds_) platoons.insert(p);
  for (const auto& [p, c] : counts) platoons.insert(p);
  const auto now = Clock::now();
  const std::optional<std::uint32_t> fallback = DefaultPlatoonLocked();
  std::string out = R"({"default_platoon":)" +
                    (fallback ? std::to_string(*fallback) : std::string("null")) +
                    R"(,"platoons":[)";
  bool first = true;
  for (std::uint32_t p : platoons) {
    const auto feed = feeds_.find(p);
    const bool heard = feed != feeds_.end() && feed->second.last_status;
    const Counts c = counts.count(p) ? counts.at(p) : Counts{};
    nlohmann::json monitor{
        {"live", heard && feed->second.monitor_live},
        {"age_s", heard
                      ? nlohmann::json(
                            std::chrono::duration<double>(now - *feed->second.last_status).count())
                      : nlohmann::json(nullptr)}};
    nlohmann::json alarms{
        {"active", c.active},
        {"unacknowledged", c.unacknowledged},
        {"attention", c.attention},
        {"worst_severity", SeverityOfRank(c.worst) ? nlohmann::json(SeverityOfRank(c.worst))
                                                   : nlohmann::json(nullptr)}};
    if (!first) out += ',';
    first = false;
    out += R"({"platoon":)" + std::to_string(p) + R"(,"monitor":)" + monitor.dump() +
           R"(,"alarms":)" + alarms.dump() + R"(,"status":)" +
           (feed != feeds_.end() ? feed->second.summary : std::string("null")) + "}";
  }
  return out + "]}";
}

std::string WebHub::StateJsonLocked(std::optional<std::uint32_t> requested) const {
  const std::optional<std::uint32_t> platoon = requested ? requested : DefaultPlatoonLocked();
  const auto feed = platoon ? feeds_.find(*platoon) : feeds_.end();
  const PlatoonFeed* f = feed != feeds_.end() ? &feed->second : nullptr;
  const double age = f && f->last_status
                         ? std::chrono::duration<double>(Clock::now() - *f->last_status).count()
                         : -1.0;
  nlohmann::json server{{"db", options_.db},
                        {"status_rate_hz", options_.status_rate_hz},
                        {"trend_s", options_.trend_s},
                        {"started_unix_ms", started_unix_ms_}};
  nlohmann::json monitor{
      {"live", f != nullptr && f->monitor_live},
      {"age_s", f && f->last_status ? nlohmann::json(age) : nlohmann::json(nullptr)}};
  std::string out = R"({"server":)" + server.dump() + R"(,"platoon":)" +
                    (platoon ? std::to_string(*platoon) : std::string("null")) + R"(,"fleet":)" +
                    FleetJsonLocked() + R"(,"monitor":)" + monitor.dump() + R"(,"alarms":[)";
  bool first = true;
  for (const auto& [id, json] : alarms_) {
    if (!first) out += ',';
    first = false;
    out += json;
  }
  out += R"(],"status":)" + (f ? f->status : std::string("null")) + R"(,"trend":[)";
  first = true;
  if (f) {
    for (const auto& [t, json] : f->trend) {
      if (!first) out += ',';
      first = false;
      out += json;
    }
  }
  return out + "]}";
}

std::shared_ptr<EventStream> WebHub::OpenStream(std::optional<std::uint32_t> platoon) {
  std::lock_guard<std::mutex> lock(mutex_);
  streams_.erase(std::remove_if(streams_.begin(), streams_.end(),
                                [](const std::weak_ptr<EventStream>& w) { return w.expired(); }),
                 streams_.end());
  if (static_cast<int>(streams_.size()) >= options_.max_streams) return nullptr;
  auto stream = std::make_shared<EventStream>(platoon);
  stream->Push("retry: 1000\n\n", options_.stream_backlog);
  stream->Push(SseFrame("snapshot", StateJsonLocked(platoon)), options_.stream_backlog);
  streams_.push_back(stream);
  return stream;
}

HttpReply WebHub::RequestAck(const std::string& alarm_id, const std::string& operator_name,
                             std::chrono::milliseconds timeout) {
  std::future<HttpReply> reply;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    AckRequest r{alarm_id, operator_name, {}};
    reply = r.reply.get_future();
    acks_.push_back(std::move(r));
  }
  if (options_.wake_console) options_.wake_console();
  if (reply.wait_for(timeout) != std::future_status::ready) {
    return {503,
            ErrorJson(503, "the console did not answer within " + std::to_string(timeout.count()) +
                               " ms (it may still apply it: reload to see)")};
  }
  return reply.get();
}

void WebHub::CloseAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const std::weak_ptr<EventStream>& w : streams_) {
    if (std::shared_ptr<EventStream> s = w.lock()) s->Close();
  }
  streams_.clear();
}

int WebHub::open_streams() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(
      std::count_if(streams_.begin(), streams_.end(),
                    [](const std::weak_ptr<EventStream>& w) { return !w.expired(); }));
}

}  // namespace fdi::services
