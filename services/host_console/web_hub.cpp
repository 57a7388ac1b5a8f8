#include "web_hub.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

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

void WebHub::SetBoard(const AlarmBoard& board) {
  std::lock_guard<std::mutex> lock(mutex_);
  alarms_.clear();
  for (const auto& [id, entry] : board.entries()) alarms_[id] = AlarmEntryJson(entry);
  BroadcastLocked(SseFrame("snapshot", StateJsonLocked()));
}

void WebHub::UpdateAlarm(const BoardEntry& entry) {
  std::string json = AlarmEntryJson(entry);
  std::lock_guard<std::mutex> lock(mutex_);
  BroadcastLocked(SseFrame("alarm", json));
  alarms_[entry.latest.alarm.alarm_id()] = std::move(json);
}

void WebHub::UpdateStatus(const msg::FleetStatus& status, std::int64_t received_unix_ms,
                          Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_status_ = now;
  const auto period = std::chrono::duration<double>(1.0 / options_.status_rate_hz);
  if (last_sent_ && now - *last_sent_ < period) return;  // decimated: the page gets ≤ rate Hz
  last_sent_ = now;
  status_ = StatusPointJson(status, received_unix_ms);
  const double t = status.t_s();
  if (!trend_.empty() && t < trend_.back().first) trend_.clear();  // a new monitor run
  trend_.emplace_back(t, StatusPointJson(status, received_unix_ms, StatusDetail::kPlotted));
  while (!trend_.empty() && t - trend_.front().first > options_.trend_s) trend_.pop_front();
  BroadcastLocked(SseFrame("status", status_));
  if (!monitor_live_) {
    monitor_live_ = true;
    BroadcastLocked(SseFrame("monitor", R"({"live":true,"age_s":0})"));
  }
}

void WebHub::CheckMonitor(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!monitor_live_ || !last_status_) return;
  const double age = std::chrono::duration<double>(now - *last_status_).count();
  if (age <= options_.monitor_timeout_s) return;
  monitor_live_ = false;
  BroadcastLocked(SseFrame("monitor", nlohmann::json{{"live", false}, {"age_s", age}}.dump()));
}

std::vector<AckRequest> WebHub::TakeAckRequests() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<AckRequest> out;
  out.swap(acks_);
  return out;
}

std::string WebHub::StateJson() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return StateJsonLocked();
}

std::string WebHub::StateJsonLocked() const {
  const double age =
      last_status_ ? std::chrono::duration<double>(Clock::now() - *last_status_).count() : -1.0;
  nlohmann::json server{{"db", options_.db},
                        {"status_rate_hz", options_.status_rate_hz},
                        {"trend_s", options_.trend_s},
                        {"started_unix_ms", started_unix_ms_}};
  nlohmann::json monitor{{"live", monitor_live_},
                         {"age_s", last_status_ ? nlohmann::json(age) : nlohmann::json(nullptr)}};
  std::string out =
      R"({"server":)" + server.dump() + R"(,"monitor":)" + monitor.dump() + R"(,"alarms":[)";
  bool first = true;
  for (const auto& [id, json] : alarms_) {
    if (!first) out += ',';
    first = false;
    out += json;
  }
  out += R"(],"status":)" + status_ + R"(,"trend":[)";
  first = true;
  for (const auto& [t, json] : trend_) {
    if (!first) out += ',';
    first = false;
    out += json;
  }
  return out + "]}";
}

std::shared_ptr<EventStream> WebHub::OpenStream() {
  std::lock_guard<std::mutex> lock(mutex_);
  streams_.erase(std::remove_if(streams_.begin(), streams_.end(),
                                [](const std::weak_ptr<EventStream>& w) { return w.expired(); }),
                 streams_.end());
  if (static_cast<int>(streams_.size()) >= options_.max_streams) return nullptr;
  auto stream = std::make_shared<EventStream>();
  stream->Push("retry: 1000\n\n", options_.stream_backlog);
  stream->Push(SseFrame("snapshot", StateJsonLocked()), options_.stream_backlog);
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
