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
#include "monitor_silence.hpp"
#include "web_json.hpp"

namespace fdi::services {

/// How the web page is fed. Defaults: each platoon's statuses at ≤ 5 Hz, 300 s of trend kept
/// per platoon for a page that opens mid-run, the fleet summary at ≤ 1 Hz, at most 16 live
/// streams, a stream that falls 4096 events behind is closed (its page reconnects and starts
/// again from a snapshot, so nothing is lost), a platoon's monitor is silent after 2 s without
/// a FleetStatus of that platoon; the page shows the first platoon heard unless it asks for
/// another (or default_platoon says which: host_console --platoon).
struct WebHubOptions {
  double status_rate_hz = 5.0;
  double fleet_rate_hz = 1.0;
  std::optional<std::uint32_t> default_platoon;
  double trend_s = 300.0;
  int max_streams = 16;
  std::size_t stream_backlog = 4096;
  double monitor_timeout_s = kMonitorSilentAfter_s;
  std::string db;  ///< Shown on the page.
  /// Called (from an HTTP thread) when an acknowledgement waits for the console's loop.
  std::function<void()> wake_console;
};

/// One Server-Sent Events client: the frames queued for it since it opened.
class EventStream {
 public:
  /// `platoon`: whose statuses it is sent (none: the hub's default platoon).
  explicit EventStream(std::optional<std::uint32_t> platoon = std::nullopt) : platoon_(platoon) {}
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
  const std::optional<std::uint32_t> platoon_;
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
/// and the HTTP server's threads: the JSON of the current board, of every platoon's status and
/// trend and of the fleet (one console for the platoons of many monitors), the live
/// event streams (each follows one platoon's statuses; alarms and the fleet go to all), and
/// the queue of acknowledgements. Thread-safe.
class WebHub {
 public:
  using Clock = std::chrono::steady_clock;
  explicit WebHub(WebHubOptions options);

  // --- the console's loop ---
  /// Replaces every alarm and tells every stream (a snapshot event).
  void SetBoard(const AlarmBoard& board);
  /// One alarm changed: an `alarm` event.
  void UpdateAlarm(const BoardEntry& entry);
  /// A FleetStatus arrived; kept, and sent on (a `status` event to the streams that follow its
  /// platoon, a trend point) at most status_rate_hz times a second per platoon; the fleet
  /// summary (a `fleet` event to every stream) at most fleet_rate_hz.
  void UpdateStatus(const msg::FleetStatus& status, std::int64_t received_unix_ms,
                    Clock::time_point now, const ConsoleClock& console = {});
  /// Sends a `monitor` event (to the streams that follow the platoon) and a `fleet` event when
  /// a platoon's monitor falls silent or is heard again.
  void CheckMonitor(Clock::time_point now);
  /// The acknowledgements asked for since the last call.
  std::vector<AckRequest> TakeAckRequests();

  // --- HTTP threads ---
  /// The body of GET /api/state (and of the `snapshot` event) for `platoon` (none: the default
  /// platoon, the first heard unless default_platoon names one).
  std::string StateJson(std::optional<std::uint32_t> platoon = std::nullopt) const;
  /// The body of GET /api/fleet (and of the `fleet` event): every platoon heard, by status or
  /// alarm, with its monitor's state, vehicle states and alarm counts.
  std::string FleetJson() const;
  /// A new stream following `platoon`'s statuses (none: the default platoon) whose first
  /// frames are `retry` and a snapshot; nullptr if max_streams are open.
  std::shared_ptr<EventStream> OpenStream(std::optional<std::uint32_t> platoon = std::nullopt);
  /// Queues an acknowledgement for the console's loop and waits for its answer; 503 if the
  /// loop does not answer within `timeout`.
  HttpReply RequestAck(const std::string& alarm_id, const std::string& operator_name,
                       std::chrono::milliseconds timeout);
  /// Closes every stream (at shutdown).
  void CloseAll();
  int open_streams() const;
  int max_streams() const { return options_.max_streams; }

 private:
  /// One platoon as the page is fed it.
  struct PlatoonFeed {
    std::string status = "null";                       ///< Latest StatusPoint JSON.
    std::deque<std::pair<double, std::string>> trend;  ///< (t_s, StatusPoint JSON)
    std::optional<Clock::time_point> last_status, last_sent;
    bool monitor_live = false;
    std::string summary = "null";  ///< Its FleetStatus in the fleet's terms (FleetJson).
  };
  /// What the fleet's alarm counts need of one alarm.
  struct AlarmFacts {
    std::uint32_t platoon = 0;
    bool active = false, unacknowledged = false, cleared = false;
    int severity = 0;  ///< 1 low .. 4 critical
  };
  static AlarmFacts FactsOf(const BoardEntry& entry);
  std::string StateJsonLocked(std::optional<std::uint32_t> platoon) const;
  std::string FleetJsonLocked() const;
  /// The platoon a stream or request without one follows: the configured or first heard.
  std::optional<std::uint32_t> DefaultPlatoonLocked() const;
  void BroadcastLocked(const std::string& frame);
  /// Sends `frame` to the streams that follow `platoon`.
  void SendToFollowersLocked(std::uint32_t platoon, const std::string& frame);
  /// Sends every stream the snapshot of the platoon it follows.
  void BroadcastSnapshotsLocked();
  void MaybeSendFleetLocked(Clock::time_point now, bool at_once);

  const WebHubOptions options_;
  const std::int64_t started_unix_ms_;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> alarms_;  ///< alarm id → AlarmEntry JSON
  std::map<std::string, AlarmFacts> alarm_facts_;
  std::map<std::uint32_t, PlatoonFeed> feeds_;
  std::optional<std::uint32_t> first_heard_;
  std::optional<Clock::time_point> fleet_sent_;
  std::vector<std::weak_ptr<EventStream>> streams_;
  std::vector<AckRequest> acks_;
};

/// `event: <name>` + `data: <json>`, one SSE frame.
std::string SseFrame(const std::string& event, const std::string& json);

}  // namespace fdi::services
