#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <mutex>
#include <vector>

namespace fdi::services {

/// Wakes a service's main thread when data arrives or a shutdown is requested; nothing polls.
/// A Waker is told of a shutdown (InstallShutdownHandlers' signal thread notifies every live
/// one), so WaitUntil returns at once on SIGINT/SIGTERM.
///
/// Why not Fast DDS 2.9's WaitSet with a StatusCondition per reader and a GuardCondition for
/// shutdown: it would work as well, but every loop here also waits on its own deadlines
/// (frame waits, status periods, ticks) and drains its readers with take_next_sample anyway;
/// a listener that only notifies this Waker (DataWaker) is the smaller mechanism.
class Waker {
 public:
  Waker();
  ~Waker();
  Waker(const Waker&) = delete;
  Waker& operator=(const Waker&) = delete;

  void Notify();
  /// Waits until notified, `deadline`, or a shutdown request.
  /// @return true if notified (false at the deadline or on a shutdown request).
  bool WaitUntil(std::chrono::steady_clock::time_point deadline);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

/// A reader's listener that only wakes `waker` when data arrives or a writer's liveliness
/// changes (STYLE: listeners do no heavy work and never throw; the main thread takes the
/// samples).
class DataWaker : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit DataWaker(Waker* waker) : waker_(waker) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;

 private:
  Waker* waker_;
};

/// A DataWaker that also remembers the writers whose liveliness was lost (MANUAL_BY_TOPIC lease
/// over: a killed or stopped process), for the main thread to take.
class LivelinessWaker : public DataWaker {
 public:
  using DataWaker::DataWaker;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  /// The writers that lost their liveliness since the last call.
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> TakeLostWriters();

 private:
  std::mutex mutex_;
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> lost_;
};

/// The readers matched to `writer` / the writers matched to `reader` now.
int MatchedReaders(eprosima::fastdds::dds::DataWriter* writer);
int MatchedWriters(eprosima::fastdds::dds::DataReader* reader);

/// Waits (bounded, shutdown-aware) until `writer` has at least `at_least` matched readers.
/// @return whether it got there.
bool WaitForMatch(eprosima::fastdds::dds::DataWriter* writer, int at_least,
                  std::chrono::steady_clock::duration timeout);
/// The same for the writers matched to `reader`.
bool WaitForMatch(eprosima::fastdds::dds::DataReader* reader, int at_least,
                  std::chrono::steady_clock::duration timeout);

}  // namespace fdi::services
