#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "alarm_board.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// How the web page is fed. Defaults: statuses at ≤ 5 Hz, 300 s of trend kept for a page that
/// opens mid-run, at most 16 live streams, a stream that falls 4096 events behind is closed
/// (its page reconnects and starts again from a snapshot, so nothing is lost), the monitor is
/// silent after 2 s without a FleetStatus.
struct WebHubOptions {
  double status_rate_hz = 5.0;
  double trend_s = 300.0;
  int max_streams = 16;
  std::size_t stream_backlog = 4096;
  double monitor_timeout_s = 2.0;
  std::string db;  ///< Shown on the page.
  /// Called (from an HTTP thread) when an acknowledgement waits for the console's loop.
  std::function<void()> wake_console;
};

/// One Server-Sent Events client: the frames queued for it since it opened.
class EventStream {
 public:
  enum class Next { kFrame, kIdle, kClosed };
  /// Waits up to `timeout` for the next frame.
  Next Wait(std::string* frame, std::chrono::milliseconds timeout);
  void Close();

 private:
  friend class WebHub;
  /// Queues a frame; closes the stream instead if it is `backlog` frames behind.
  void Push(const std::string& frame, std::size_t backlog);
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::string> frames_;
  bool closed_ = false;
};

/// What an HTTP request for an acknowledgement gets back.
struct HttpReply {
  int status = 200;
  std::string body;  ///< JSON.
};

/// An acknowledgement asked for on the page, waiting for the console's loop.
struct AckRequest {
  std::string alarm_id;
  std::string operator_name;
  std::promise<HttpReply> reply;
};

/// The bridge between the console's loop (which owns the DDS readers, the store and the board)
/// and the HTTP server's threads: the JSON of the current board, status and trend, the live
/// event streams, and the queue of acknowledgements. Thread-safe.
class WebHub {
 public:
  using Clock = std::chrono::steady_clock;
  explicit WebHub(WebHubOptions options);

  // --- the console's loop ---
  /// Replaces every alarm and tells every stream (a snapshot event).
  void SetBoard(const AlarmBoard& board);
  /// One alarm changed: an `alarm` event.
  void UpdateAlarm(const BoardEntry& entry);
  /// A FleetStatus arrived; kept, and sent on (a `status` event, a trend point) at most
  /// status_rate_hz times a second.
  void UpdateStatus(const msg::FleetStatus& status, std::int64_t received_unix_ms,
                    Clock::time_point now);
  /// Sends a `monitor` event when the monitor falls silent or is heard again.
  void CheckMonitor(Clock::time_point now);
  /// The acknowledgements asked for since the last call.
  std::vector<AckRequest> TakeAckRequests();

  // --- HTTP threads ---
  /// The body of GET /api/state (and of the `snapshot` event).
  std::string StateJson() const;
  /// A new stream whose first frames are `retry` and a snapshot; nullptr if max_streams are
  /// open.
  std::shared_ptr<EventStream> OpenStream();
  /// Queues an acknowledgement for the console's loop and waits for its answer; 503 if the
  /// loop does not answer within `timeout`.
  HttpReply RequestAck(const std::string& alarm_id, const std::string& operator_name,
                       std::chrono::milliseconds timeout);
  /// Closes every stream (at shutdown).
  void CloseAll();
  int open_streams() const;
  int max_streams() const { return options_.max_streams; }

 private:
  std::string StateJsonLocked() const;
  void BroadcastLocked(const std::string& frame);

  const WebHubOptions options_;
  const std::int64_t started_unix_ms_;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> alarms_;         ///< alarm id → AlarmEntry JSON
  std::string status_ = "null";                       ///< Latest StatusPoint JSON.
  std::deque<std::pair<double, std::string>> trend_;  ///< (t_s, StatusPoint JSON)
  std::optional<Clock::time_point> last_status_, last_sent_;
  bool monitor_live_ = false;
  std::vector<std::weak_ptr<EventStream>> streams_;
  std::vector<AckRequest> acks_;
};

/// `event: <name>` + `data: <json>`, one SSE frame.
std::string SseFrame(const std::string& event, const std::string& json);

}  // namespace fdi::services
