#include "history_writer.hpp"

#include <spdlog/spdlog.h>

#include <string>
#include <utility>

namespace fdi::services {

HistoryWriter::HistoryWriter(AlarmStore* store, HistoryWriterOptions options)
    : store_(store), options_(options), busy_timeout_(store->busy_timeout()) {}

bool HistoryWriter::WriteOldest(std::vector<StoredChange>* stored, std::optional<bool>* ack_new) {
  const Write& w = held_.front();
  try {
    if (w.change) {
      if (const std::optional<std::int64_t> row = store_->Insert(*w.change, w.received_unix_ms)) {
        stored->push_back({*row, *w.change, w.received_unix_ms, false});
      }
    } else {
      const bool fresh = store_->InsertAck(w.ack.alarm_id, w.ack.operator_name, w.ack.unix_ms);
      if (ack_new != nullptr) *ack_new = fresh;
    }
  } catch (const StoreBusyError& e) {
    const auto now = std::chrono::steady_clock::now();
    if (!locked_since_) {
      locked_since_ = now;
      // Retried at every turn of the console's loop: wait a little each time, not the whole
      // busy timeout, so that the loop goes on (acknowledgements, statuses).
      store_->set_busy_timeout(options_.retry_busy_timeout);
    }
    if (now >= next_warning_) {
      const auto locked_s =
          std::chrono::duration_cast<std::chrono::seconds>(now - *locked_since_).count();
      spdlog::warn(
          "{}: locked by another process for {} s: {} alarm change(s) and acknowledgement(s) "
          "held in memory, retried until it lets go (the console stops at {} held)",
          store_->path(), locked_s, held_.size(), options_.max_held);
      next_warning_ = now + std::chrono::seconds(10);
    }
    return false;
  }
  held_.pop_front();
  return true;
}

std::vector<StoredChange> HistoryWriter::Flush() {
  std::vector<StoredChange> stored = std::move(stored_);
  stored_.clear();
  while (!held_.empty() && WriteOldest(&stored, nullptr)) {
  }
  EndTurn();
  return stored;
}

void HistoryWriter::EndTurn() {
  if (held_.empty() && locked_since_) {
    const auto locked_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::steady_clock::now() - *locked_since_)
                               .count();
    spdlog::info("{}: no longer locked (after {} ms); every held write is stored", store_->path(),
                 locked_ms);
    store_->set_busy_timeout(busy_timeout_);
    locked_since_.reset();
    next_warning_ = {};
  }
  if (held_.size() > options_.max_held) {
    const auto locked_s = std::chrono::duration_cast<std::chrono::seconds>(
                              std::chrono::steady_clock::now() - *locked_since_)
                              .count();
    throw StoreError(store_->path() + ": locked by another process for " +
                     std::to_string(locked_s) + " s: " + std::to_string(held_.size()) +
                     " alarm changes and acknowledgements held in memory are not stored (at "
                     "most " +
                     std::to_string(options_.max_held) +
                     " are held); end the other process's transaction and restart the console");
  }
}

std::vector<StoredChange> HistoryWriter::Finish() {
  if (held_.empty()) return Flush();
  store_->set_busy_timeout(busy_timeout_);
  std::vector<StoredChange> stored = Flush();
  if (!held_.empty()) {
    throw StoreError(store_->path() +
                     ": still locked by another process: " + std::to_string(held_.size()) +
                     " alarm changes and acknowledgements held in memory are not stored");
  }
  return stored;
}

std::vector<StoredChange> HistoryWriter::AddChange(const msg::Alarm& a,
                                                   std::int64_t received_unix_ms) {
  Write w;
  w.change = a;
  w.received_unix_ms = received_unix_ms;
  held_.push_back(std::move(w));
  if (locked_since_) {  // retried at the next Flush: a burst costs one wait, not one each
    EndTurn();
    return {};
  }
  return Flush();
}

std::optional<bool> HistoryWriter::AddAck(const StoredAck& ack) {
  Write w;
  w.ack = ack;
  held_.push_back(std::move(w));
  if (locked_since_) {
    EndTurn();
    return std::nullopt;
  }
  std::optional<bool> fresh;
  while (!held_.empty() && WriteOldest(&stored_, &fresh)) {
  }
  EndTurn();
  return held_.empty() ? fresh : std::nullopt;
}

}  // namespace fdi::services
