#include "fdi/services/listeners.hpp"

#include "fdi/services/runtime.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

void Waker::Notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  cv_.notify_one();
}

bool Waker::WaitUntil(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  // Wake at least every 50 ms to notice a shutdown request (a signal handler cannot notify).
  while (!pending_) {
    if (ShutdownRequested()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(50)));
  }
  pending_ = false;
  return true;
}

void ReaderEvents::on_data_available(DataReader*) {
  if (waker_ != nullptr) waker_->Notify();
}

void ReaderEvents::on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& s) {
  matched_.store(s.current_count);
}

void ReaderEvents::on_liveliness_changed(DataReader*, const LivelinessChangedStatus& s) {
  alive_.store(s.alive_count);
  if (waker_ != nullptr) waker_->Notify();
}

void ReaderEvents::on_requested_deadline_missed(DataReader*, const RequestedDeadlineMissedStatus&) {
  ++deadlines_;
}

void ReaderEvents::on_requested_incompatible_qos(DataReader*,
                                                 const RequestedIncompatibleQosStatus&) {
  ++incompatible_;
}

void WriterEvents::on_publication_matched(DataWriter*, const PublicationMatchedStatus& s) {
  matched_.store(s.current_count);
}

}  // namespace fdi::services
