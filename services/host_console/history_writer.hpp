#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "alarm_store.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// HistoryWriter's bound. Defaults: at most 10000 writes held (≈ 100 s of a platoon in
/// trouble; some MB); while the file is locked, each retry waits 100 ms for it.
struct HistoryWriterOptions {
  std::size_t max_held = 10000;
  std::chrono::milliseconds retry_busy_timeout{100};
};

/// The console's writes to its AlarmStore — changes and acknowledgements, in the order they
/// came — none lost to a file that another process holds locked (nor the console stopped at
/// the first alarm). A write waits the store's busy timeout for the lock; a write
/// that still finds the file locked is held in memory with every later one (Add then only
/// holds), and they are retried, oldest first, at each Flush, which then waits only
/// `retry_busy_timeout`, so that the console's loop goes on. Held too many, it gives up:
/// StoreError naming the file, how long it has been locked and how many writes are held
/// (held() lists them, so that the caller can say what was not stored).
class HistoryWriter {
 public:
  /// A write that is held or done.
  struct Write {
    std::optional<msg::Alarm> change;  ///< A change, or else `ack`.
    std::int64_t received_unix_ms = 0;
    StoredAck ack;
  };
  explicit HistoryWriter(AlarmStore* store, HistoryWriterOptions options = {});

  /// Stores `a` after what is held. Returns the changes stored now, oldest first (new ones
  /// only: a redelivered change is not among them): `a` with its row unless the file is still
  /// locked. @throws StoreError (not StoreBusyError) as Flush.
  std::vector<StoredChange> AddChange(const msg::Alarm& a, std::int64_t received_unix_ms);
  /// Stores an acknowledgement after what is held: whether it was new to the store, nullopt
  /// if it is held. The changes that were stored first are left for the next Flush.
  std::optional<bool> AddAck(const StoredAck& ack);
  /// Retries what is held; returns the changes stored (as AddChange). @throws StoreError for
  /// another failure than a lock, or with more than `max_held` writes held.
  std::vector<StoredChange> Flush();
  /// The last Flush, waiting up to the store's own busy timeout once more. @throws StoreError
  /// if writes are still held (held() lists them), or as Flush.
  std::vector<StoredChange> Finish();
  const std::deque<Write>& held() const { return held_; }

 private:
  /// Writes the oldest held write; false if the file is locked.
  bool WriteOldest(std::vector<StoredChange>* stored, std::optional<bool>* ack_new);
  /// After writing: the end of a lock (the busy timeout restored), the bound.
  void EndTurn();

  AlarmStore* store_;
  HistoryWriterOptions options_;
  std::chrono::milliseconds busy_timeout_;  ///< The store's own, restored when unlocked.
  std::deque<Write> held_;
  std::optional<std::chrono::steady_clock::time_point> locked_since_;
  std::chrono::steady_clock::time_point next_warning_{};
  std::vector<StoredChange> stored_;  ///< Stored by AddAck, returned by the next call.
};

}  // namespace fdi::services
