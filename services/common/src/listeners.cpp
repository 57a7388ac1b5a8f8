#include "fdi/services/listeners.hpp"

#include <functional>

#include "fdi/services/runtime.hpp"
#include "shutdown_registry.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

Waker::Waker() { internal::RegisterWaker(this); }
Waker::~Waker() { internal::UnregisterWaker(this); }

void Waker::Notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  cv_.notify_one();
}

bool Waker::WaitUntil(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_until(lock, deadline, [&] { return pending_ || ShutdownRequested(); });
  const bool notified = pending_ && !ShutdownRequested();
  pending_ = false;
  return notified;
}

void DataWaker::on_data_available(DataReader*) { waker_->Notify(); }

void DataWaker::on_liveliness_changed(DataReader*, const LivelinessChangedStatus&) {
  waker_->Notify();
}

void LivelinessWaker::on_liveliness_changed(DataReader* reader, const LivelinessChangedStatus& s) {
  if (s.not_alive_count_change > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    lost_.push_back(s.last_publication_handle);
  }
  DataWaker::on_liveliness_changed(reader, s);
}

std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> LivelinessWaker::TakeLostWriters() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> out;
  out.swap(lost_);
  return out;
}

int MatchedReaders(DataWriter* writer) {
  PublicationMatchedStatus s;
  writer->get_publication_matched_status(s);
  return s.current_count;
}

int MatchedWriters(DataReader* reader) {
  SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count;
}

namespace {
// Matching is announced by discovery, which has no event the main thread waits on here: look
// every 10 ms, at most `timeout`.
bool WaitFor(const std::function<int()>& count, int at_least,
             std::chrono::steady_clock::duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count() < at_least) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (!SleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(10))) return false;
  }
  return true;
}
}  // namespace

bool WaitForMatch(DataWriter* writer, int at_least, std::chrono::steady_clock::duration timeout) {
  return WaitFor([writer] { return MatchedReaders(writer); }, at_least, timeout);
}

bool WaitForMatch(DataReader* reader, int at_least, std::chrono::steady_clock::duration timeout) {
  return WaitFor([reader] { return MatchedWriters(reader); }, at_least, timeout);
}

}  // namespace fdi::services
