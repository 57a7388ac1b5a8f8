#pragma once

#include <cstdint>

#include "fdi/services/metrics.hpp"
#include "fdiPubSubTypes.h"

namespace prometheus {
class Counter;
class Gauge;
}  // namespace prometheus

namespace fdi::services {

/// The DDS matches of the console's endpoints at one moment.
struct ConsoleMatches {
  int alarm_writers = 0;   ///< Writers matched to the fdi/alarm reader (monitors).
  int status_writers = 0;  ///< Writers matched to the fdi/fleet_status reader.
  int ack_writers = 0;     ///< Writers matched to the fdi/alarm_ack reader (other consoles).
  int ack_readers = 0;     ///< Readers matched to the fdi/alarm_ack writer.
};

/// The console's Prometheus metrics (services/README.md lists them): alarm changes received by
/// level and event (redeliveries of TRANSIENT_LOCAL included), those new to the store, the
/// FleetStatus samples received, the DDS matches. No DDS: the console calls it.
class ConsoleMetrics {
 public:
  explicit ConsoleMetrics(prometheus::Registry& registry);
  /// An alarm change taken from fdi/alarm; `stored`: it was new to the history.
  void AlarmReceived(const msg::Alarm& a, bool stored);
  /// A change received earlier stored now (it waited for a lock on the history).
  void AlarmStored();
  void StatusReceived();
  void Matches(const ConsoleMatches& m);

 private:
  AlarmChangeCounter received_;
  prometheus::Counter *stored_, *statuses_;
  prometheus::Gauge *alarm_writers_, *status_writers_, *ack_writers_, *ack_readers_;
};

}  // namespace fdi::services
