#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fdi/services/dds_node.hpp"
#include "fdi/services/platoon_clock.hpp"

namespace fdi::msg {
class ClockReply;
}

namespace fdi::services {

/// A reader's listener that hands its reader to a handler attached later, on Fast DDS's listener
/// thread; once detached it does nothing. It outlives the node's readers (declared before the
/// node, as every listener here), its handler need not.
class ForwardingListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void Attach(std::function<void(eprosima::fastdds::dds::DataReader*)> handler);
  void Detach();
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

 private:
  std::mutex mutex_;
  std::function<void(eprosima::fastdds::dds::DataReader*)> handler_;
};

/// The platoon clock's exchanges over DDS (fdi/clock_request, fdi/clock_reply;
/// docs/NETWORK.md "Clocks"): NTP's four timestamps (RFC 5905 §8) with the steady clock on the
/// requester's side and the platoon clock on the server's.
///
/// Asking: every `period_s` a request per followed platoon, to the agent followed (or, before
/// one is, or when it has been silent kServerSilentS, or with `ask_every_agent`, to every agent
/// of the platoon); each reply from the best server heard — the lowest stratum, then the lowest
/// vehicle — feeds that platoon's PlatoonClock. A reply must echo a request this process sent
/// within the last kPendingRequests (the seq and its t1), else it is dropped.
/// Answering (an agent, `vehicle` ≥ 0): once its own platoon clock is known, to every request
/// for its platoon addressed to it or to every agent, t2 stamped as the request is taken and t3
/// just before the reply is written, both on Fast DDS's listener thread.
class ClockService {
 public:
  using Steady = std::chrono::steady_clock;
  /// The service's listeners: declared before the DdsNode, so that they outlive its readers.
  struct Listeners {
    ForwardingListener requests, replies;
  };
  struct Options {
    std::string requester;  ///< this process's name on the wire, unique (≤ 64 chars)
    int vehicle = -1;       ///< this agent's vehicle; −1: not an agent
    double period_s = 0.5;  ///< between two requests of one platoon, at first
    /// between two requests once kFastExchanges fed the clock: every exchange of every process
    /// reaches every participant's reader, so 20 agents at 0.5 s added half again to the
    /// packets of a 100 Hz platoon and starved a loaded monitor (integration.cpu_overload);
    /// at 2 s the drift's extrapolation between exchanges cost a monitor 3.4 ms
    double steady_period_s = 1.0;
    bool ask_every_agent = false;  ///< the monitor, the console: every agent's PeerClock
  };
  static constexpr int kFastExchanges = 8;
  /// A server unheard this long is not followed (longer than steady_period_s).
  static constexpr double kServerSilentS = 5.0;
  static constexpr int kPendingRequests = 32;
  static constexpr int kRoundTripWindow = 8;

  /// @param platoons the platoons followed (an agent: its own), each with the clock this
  /// process keeps of it; the clocks outlive this object, as `node` and `listeners` do.
  ClockService(DdsNode& node, Listeners& listeners, Options options,
               std::map<int, PlatoonClock*> platoons);
  ~ClockService();
  ClockService(const ClockService&) = delete;
  ClockService& operator=(const ClockService&) = delete;

  /// Follows `platoon`'s clock too, with `clock` (which outlives this object), from the next
  /// round of requests on (a console learns the platoons from their statuses). Not an agent's.
  void Follow(int platoon, PlatoonClock* clock);
  /// Waits until `platoon`'s clock is known here, `deadline` or a shutdown request.
  bool WaitSynced(int platoon, Steady::time_point deadline);
  /// The agents of `platoon` heard within kServerSilentS, by vehicle.
  std::vector<PeerClock> Peers(int platoon) const;

 private:
  struct Pending {
    std::uint64_t seq = 0;
    std::int64_t t1_ns = 0;
  };
  struct Followed {
    PlatoonClock* clock = nullptr;
    std::map<int, PeerClock> peers;
    std::map<int, std::deque<double>> round_trips;
    std::deque<Pending> pending;
    int server = -1;  // followed
    int fed = 0;      // exchanges given to the clock
    Steady::time_point next_ask{};
  };

  void AskLoop();
  void Ask(int platoon, Followed& f);
  void OnRequests(eprosima::fastdds::dds::DataReader* reader);
  void OnReplies(eprosima::fastdds::dds::DataReader* reader);
  void OnReply(const msg::ClockReply& r, std::int64_t t4_ns);
  // The server to follow among `f`'s peers heard by `now`: lowest stratum, then vehicle; −1.
  static int BestServer(const Followed& f, Steady::time_point now);

  Listeners& listeners_;
  Options options_;
  PlatoonClock* own_ = nullptr;  // the agent's platoon clock (answers with it)
  int own_platoon_ = -1;
  eprosima::fastdds::dds::DataWriter* request_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reply_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* reply_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* request_reader_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<int, Followed> followed_;
  std::uint64_t next_seq_ = 1;
  bool stop_ = false;
  std::thread asker_;
};

/// Writes `data` with `clock`'s time as its DDS source timestamp where the platoon clock is
/// known (every timestamp the platoon's readers compare is then in the platoon clock), else
/// with the host's.
void WriteInPlatoonTime(eprosima::fastdds::dds::DataWriter* writer, void* data,
                        const PlatoonClock& clock);

}  // namespace fdi::services
