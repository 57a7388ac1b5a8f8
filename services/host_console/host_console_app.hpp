#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "alarm_store.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// Everything `host_console` takes. Defaults: db "alarms.sqlite"; status_every_s 1 on a
/// terminal (one line redrawn in place), 5 otherwise (one line each); quiet false;
/// exit_after_s none (run until SIGINT/SIGTERM).
struct HostConsoleConfig {
  NodeConfig node;
  std::string db = "alarms.sqlite";
  std::optional<double> status_every_s;
  bool quiet = false;
  std::optional<double> exit_after_s;
};

/// The operators' terminal (DESIGN §1): prints every alarm change and diagnosis as it arrives
/// and a compact live status line, and stores each change in the AlarmStore. Alarm is
/// TRANSIENT_LOCAL, so a console started late still receives the active alarms (and the recent
/// changes of every alarm); the store makes redelivery harmless.
class HostConsoleApp {
 public:
  /// @throws StoreError, DdsError.
  explicit HostConsoleApp(HostConsoleConfig config);
  ~HostConsoleApp();
  int Run();

 private:
  void DrainAlarms();
  void DrainStatus();
  void DrainAcks();
  void PrintStatus(bool final_line);

  HostConsoleConfig config_;
  AlarmStore store_;
  std::unique_ptr<DdsNode> node_;
  Waker waker_;
  ReaderEvents alarm_events_{&waker_}, status_events_{&waker_}, ack_events_{&waker_};
  eprosima::fastdds::dds::DataReader* alarm_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* ack_reader_ = nullptr;
  bool tty_ = false;
  bool have_status_ = false;
  msg::FleetStatus status_;
  std::int64_t received_ = 0, stored_ = 0, active_ = 0;
};

/// `host_console history`: prints the stored changes (text, or one JSON line per change with
/// the fields of `fdi diagnose --events` plus alarm_id, state, seq, platoon, received_unix_ms,
/// acknowledged). `since` is Unix seconds or an ISO-8601 UTC time (2026-01-31T12:00:00).
int PrintHistory(const std::string& db, const std::optional<std::string>& since, bool json);

/// `host_console ack ID`: stores the acknowledgement and publishes it on fdi/alarm_ack.
int Acknowledge(const NodeConfig& node, const std::string& db, const std::string& id,
                const std::string& operator_name);

/// The JSON line of one change.
std::string ChangeJsonLine(const StoredChange& c);

}  // namespace fdi::services
