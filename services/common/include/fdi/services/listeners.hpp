#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <mutex>

namespace fdi::services {

/// Wakes a service's main thread when data arrives. Listeners run on Fast DDS threads: they
/// only notify, never take samples or throw (STYLE: listeners do no heavy work).
class Waker {
 public:
  void Notify();
  /// Waits until notified or `deadline`; returns early (false) on a shutdown request too.
  /// @return true if notified.
  bool WaitUntil(std::chrono::steady_clock::time_point deadline);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

/// Counts matched writers and data/liveliness/deadline events of one reader, and wakes `waker`
/// when data arrives.
class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderEvents(Waker* waker = nullptr) : waker_(waker) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;

  int matched() const { return matched_.load(); }
  int alive_writers() const { return alive_.load(); }
  long deadlines_missed() const { return deadlines_.load(); }
  long incompatible_qos() const { return incompatible_.load(); }

 private:
  Waker* waker_;
  std::atomic<int> matched_{0};
  std::atomic<int> alive_{0};
  std::atomic<long> deadlines_{0};
  std::atomic<long> incompatible_{0};
};

/// Counts matched readers of one writer.
class WriterEvents : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  int matched() const { return matched_.load(); }

 private:
  std::atomic<int> matched_{0};
};

/// Waits (bounded, shutdown-aware) until `count()` ≥ `at_least`. Returns whether it got there.
template <class Counter>
bool WaitForMatch(const Counter& c, int at_least, std::chrono::steady_clock::duration timeout);

}  // namespace fdi::services

#include "fdi/services/runtime.hpp"

namespace fdi::services {
template <class Counter>
bool WaitForMatch(const Counter& c, int at_least, std::chrono::steady_clock::duration timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (c.matched() < at_least) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (!SleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(10))) return false;
  }
  return true;
}
}  // namespace fdi::services
