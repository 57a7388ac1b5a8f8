#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "alarm_board.hpp"
#include "alarm_store.hpp"
#include "console_metrics.hpp"
#include "fdi/services/clock_service.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/metrics.hpp"
#include "fdiPubSubTypes.h"
#include "history_writer.hpp"
#include "terminal_view.hpp"
#include "web_hub.hpp"
#include "web_json.hpp"
#include "web_server.hpp"

namespace fdi::services {

/// Everything `host_console` takes. Defaults: db "alarms.sqlite"; status_every_s 1 on a
/// terminal (one line redrawn in place), 5 otherwise (one line each); quiet false;
/// exit_after_s none (run until SIGINT/SIGTERM); the web console on 127.0.0.1:8080 (plain
/// HTTP, no login: WebServerOptions), fed statuses at ≤ 5 Hz; no metrics (MetricsOptions:
/// --metrics-port, loopback when on).
struct HostConsoleConfig {
  NodeConfig node;
  std::string db = "alarms.sqlite";
  std::optional<double> status_every_s;
  bool quiet = false;
  std::optional<double> exit_after_s;
  bool web = true;
  WebServerOptions http;  ///< http.db is set from db.
  double web_status_rate_hz = 5.0;
  /// The platoon whose FleetStatus the status line shows and the web page opens on (none: the
  /// first one heard; the page lists every platoon). Alarms of every platoon are stored and on
  /// the board whatever it is.
  std::optional<std::uint32_t> platoon;
  MetricsOptions metrics;
};

/// The operators' console (DESIGN §1): prints every alarm change and diagnosis as it arrives
/// and a compact live status line, stores each change in the AlarmStore, keeps the alarm board
/// (ISA-18.2 states), and serves the web console (WebServer, fed through a WebHub), whose
/// acknowledgements it stores and publishes on fdi/alarm_ack. A history locked by another
/// process holds the writes in memory (HistoryWriter): a change is shown once stored. Alarm is
/// TRANSIENT_LOCAL, so a console started late still receives the active alarms (and the recent
/// changes of every alarm); the store makes redelivery harmless.
class HostConsoleApp {
 public:
  /// @throws StoreError, DdsError, WebError; fdi::InvalidArgument (the metrics port taken, the
  /// web console's options or files: CheckWebExposure, TLS files, operator accounts).
  explicit HostConsoleApp(HostConsoleConfig config);
  int Run();

 private:
  void DrainAlarms();
  void DrainStatus();
  void DrainAcks();
  void DrainWebAcks();
  /// Stores and applies an acknowledgement; true if it was new to the store (while the file is
  /// locked and it is held: new to the board).
  bool ApplyAck(const StoredAck& ack);
  void PrintStatus(bool final_line);
  /// Puts changes just stored on the board, the web console and the terminal.
  void ShowStored(const std::vector<StoredChange>& stored);
  /// A change or status of monitor run `run`: if it replaces the run the board shows for the
  /// platoon (a restarted monitor), stores and shows the changes that close the old run
  /// (AlarmBoard::BeginRun) and says so.
  void FollowRun(std::uint32_t platoon, const std::string& run, double t_s);
  /// Runs a HistoryWriter call; if it gives up (StoreError), first logs every write it held,
  /// so that nothing is lost unsaid.
  template <class Call>
  auto Write(Call&& call) -> decltype(call());

  HostConsoleConfig config_;
  AlarmStore store_;
  HistoryWriter writer_{&store_};
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  std::unique_ptr<ConsoleMetrics> metrics_;
  TerminalView view_;
  AlarmBoard board_;
  // Members are destroyed in the reverse order of these lines, so what calls a member is
  // declared after it: the node's readers call the listeners (DataWakers), which wake the loop
  // through waker_, as the hub does.
  // Each platoon's clock as the console follows it (outlive the clock service).
  std::map<std::uint32_t, std::unique_ptr<PlatoonClock>> clocks_;
  ClockService::Listeners clock_listeners_;
  Waker waker_;
  DataWaker alarm_events_{&waker_}, status_events_{&waker_}, ack_events_{&waker_};
  std::unique_ptr<WebHub> hub_;
  std::unique_ptr<DdsNode> node_;
  eprosima::fastdds::dds::DataReader* alarm_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* ack_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* ack_writer_ = nullptr;
  std::unique_ptr<ClockService> clock_service_;
  std::set<std::uint32_t> clocks_told_;  // platoons whose clock the log has told
  /// The console's host clock against `platoon`'s clock, followed from its first status on.
  ConsoleClock ClockOf(std::uint32_t platoon);
  // After the hub and the node, so destroyed before them: its threads call the hub.
  std::unique_ptr<WebServer> web_;
  bool have_status_ = false;
  std::optional<std::uint32_t> shown_platoon_;  // whose statuses are shown (config or first)
  std::set<std::uint32_t> other_platoons_;      // statuses of other platoons, said once each
  // Each platoon's monitor as its statuses show it: when the last came, of which run, and
  // whether that run ended or its monitor went silent (a monitor of a fleet that
  // stops is reported for every platoon it held).
  struct PlatoonMonitorSeen {
    std::chrono::steady_clock::time_point last{};
    std::string run;
    bool ended = false, silent = false;
  };
  std::map<std::uint32_t, PlatoonMonitorSeen> monitors_seen_;
  void CheckMonitorsSeen(std::chrono::steady_clock::time_point now);
  msg::FleetStatus status_;
  std::chrono::steady_clock::time_point status_received_;
  std::int64_t received_ = 0, stored_ = 0;
};

}  // namespace fdi::services
