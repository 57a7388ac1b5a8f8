#include "fdi/services/clock_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <limits>

#include "fdi/common/error.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

void ForwardingListener::Attach(std::function<void(DataReader*)> handler) {
  std::lock_guard<std::mutex> lock(mutex_);
  handler_ = std::move(handler);
}

void ForwardingListener::Detach() {
  std::lock_guard<std::mutex> lock(mutex_);
  handler_ = nullptr;
}

void ForwardingListener::on_data_available(DataReader* reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (handler_) handler_(reader);
}

namespace {
std::int64_t SteadyNow() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

eprosima::fastrtps::Time_t DdsTime(std::int64_t unix_ns) {
  return eprosima::fastrtps::Time_t(static_cast<std::int32_t>(unix_ns / 1000000000),
                                    static_cast<std::uint32_t>(unix_ns % 1000000000));
}
}  // namespace

void WriteInPlatoonTime(DataWriter* writer, void* data, const PlatoonClock& clock) {
  if (clock.synced()) {
    writer->write_w_timestamp(data, HANDLE_NIL, DdsTime(clock.NowNs()));
  } else {
    writer->write(data);
  }
}

ClockService::ClockService(DdsNode& node, Listeners& listeners, Options options,
                           std::map<int, PlatoonClock*> platoons)
    : listeners_(listeners), options_(std::move(options)) {
  if (options_.requester.empty() || options_.requester.size() > 64) {
    throw InvalidArgument("a clock requester's name must have 1..64 characters (got '" +
                          options_.requester + "')");
  }
  if (!(options_.period_s > 0.0) || !std::isfinite(options_.period_s) ||
      !(options_.steady_period_s >= options_.period_s) ||
      !std::isfinite(options_.steady_period_s)) {
    throw InvalidArgument("a clock request period must be finite and > 0");
  }
  if (options_.vehicle >= 0 && platoons.size() != 1) {
    throw InvalidArgument("an agent follows the clock of its own platoon alone");
  }
  for (const auto& [platoon, clock] : platoons) followed_[platoon].clock = clock;
  if (options_.vehicle >= 0) {
    own_platoon_ = platoons.begin()->first;
    own_ = platoons.begin()->second;
  }
  request_writer_ = node.CreateWriter(node.topic<msg::ClockRequestPubSubType>(kClockRequestTopic),
                                      ClockWriterQos());
  auto* reply_topic = node.topic<msg::ClockReplyPubSubType>(kClockReplyTopic);
  listeners_.replies.Attach([this](DataReader* r) { OnReplies(r); });
  reply_reader_ = node.CreateReader(reply_topic, ClockReaderQos(), &listeners_.replies);
  if (own_ != nullptr) {
    reply_writer_ = node.CreateWriter(reply_topic, ClockWriterQos());
    listeners_.requests.Attach([this](DataReader* r) { OnRequests(r); });
    request_reader_ = node.CreateReader(node.topic<msg::ClockRequestPubSubType>(kClockRequestTopic),
                                        ClockReaderQos(), &listeners_.requests);
  }
  asker_ = std::thread([this] { AskLoop(); });
}

ClockService::~ClockService() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  asker_.join();
  listeners_.requests.Detach();
  listeners_.replies.Detach();
}

void ClockService::AskLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_ && !ShutdownRequested()) {
    const auto now = Steady::now();
    for (auto& [platoon, f] : followed_) {
      if (now < f.next_ask) continue;
      Ask(platoon, f);
      const double period = f.fed >= kFastExchanges ? options_.steady_period_s : options_.period_s;
      f.next_ask =
          now + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(period));
    }
    cv_.wait_for(lock, std::chrono::duration<double>(options_.period_s));
  }
}

void ClockService::Ask(int platoon, Followed& f) {
  // Keeping the platoon clock, an agent has nobody to ask; the monitor and the console still
  // ask every agent (their PeerClocks), though they never keep one.
  if (f.clock->keeper() && !options_.ask_every_agent) return;
  msg::ClockRequest q;
  q.requester(options_.requester);
  q.platoon_id(static_cast<std::uint32_t>(platoon));
  const int server = BestServer(f, Steady::now());
  q.server_vehicle(options_.ask_every_agent || server < 0 ? -1 : server);
  q.seq(next_seq_++);
  q.t1_ns(SteadyNow());
  f.pending.push_back({q.seq(), q.t1_ns()});
  while (f.pending.size() > static_cast<std::size_t>(kPendingRequests)) f.pending.pop_front();
  request_writer_->write(&q);
}

void ClockService::OnRequests(DataReader* reader) {
  msg::ClockRequest q;
  SampleInfo info;
  while (reader->take_next_sample(&q, &info) == ReturnCode_t::RETCODE_OK) {
    // t2: as the request is taken (the listener runs as it arrives).
    if (!own_->synced()) continue;
    const std::int64_t t2 = own_->NowNs();
    if (!info.valid_data || static_cast<int>(q.platoon_id()) != own_platoon_ ||
        q.requester() == options_.requester ||
        (q.server_vehicle() != -1 && q.server_vehicle() != options_.vehicle)) {
      continue;
    }
    msg::ClockReply r;
    r.requester(q.requester());
    r.platoon_id(q.platoon_id());
    r.server_vehicle(static_cast<std::uint32_t>(options_.vehicle));
    r.stratum(static_cast<std::uint32_t>(std::max(0, own_->stratum())));
    r.seq(q.seq());
    r.t1_ns(q.t1_ns());
    r.t2_ns(t2);
    r.uncertainty_ns(own_->uncertainty_ns());
    r.host_clock_offset_ns(own_->HostOffsetNs());
    r.t3_ns(own_->NowNs());
    reply_writer_->write(&r);
  }
}

void ClockService::OnReplies(DataReader* reader) {
  msg::ClockReply r;
  SampleInfo info;
  while (reader->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
    const std::int64_t t4 = SteadyNow();
    if (info.valid_data && r.requester() == options_.requester) OnReply(r, t4);
  }
}

void ClockService::OnReply(const msg::ClockReply& r, std::int64_t t4_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = followed_.find(static_cast<int>(r.platoon_id()));
  if (it == followed_.end()) return;
  Followed& f = it->second;
  const int vehicle = static_cast<int>(r.server_vehicle());
  if (vehicle == options_.vehicle && f.clock == own_) return;
  // Only the echo of a request of ours, with the t1 it had.
  const bool ours = std::any_of(f.pending.begin(), f.pending.end(), [&](const Pending& p) {
    return p.seq == r.seq() && p.t1_ns == r.t1_ns();
  });
  if (!ours || r.stratum() > 1000) return;
  const auto now = Steady::now();
  const ClockExchange e{r.t1_ns(), r.t2_ns(), r.t3_ns(), t4_ns};
  const double round_trip = static_cast<double>((e.t4_ns - e.t1_ns) - (e.t3_ns - e.t2_ns));
  auto& trips = f.round_trips[vehicle];
  trips.push_back(round_trip);
  while (trips.size() > static_cast<std::size_t>(kRoundTripWindow)) trips.pop_front();
  PeerClock& p = f.peers[vehicle];
  p.vehicle = vehicle;
  p.stratum = static_cast<int>(r.stratum());
  p.host_offset_ns = r.host_clock_offset_ns();
  p.uncertainty_ns = r.uncertainty_ns();
  p.round_trip_ns = *std::min_element(trips.begin(), trips.end());
  p.heard = now;

  const int best = BestServer(f, now);
  if (best != vehicle) return;
  if (best != f.server) {
    spdlog::info("platoon {} clock: following vehicle {}'s agent (stratum {})", it->first, best,
                 p.stratum);
    f.server = best;
  }
  const int steps_before = f.clock->steps();
  const auto outcome = f.clock->Add(e, vehicle, p.stratum, p.uncertainty_ns);
  ++f.fed;
  if (outcome == ClockEstimator::Outcome::kStep || f.clock->steps() != steps_before) {
    spdlog::warn(
        "platoon {} clock: vehicle {}'s time stepped (detected {} time{}); re-converged on it",
        it->first, vehicle, f.clock->steps(), f.clock->steps() == 1 ? "" : "s");
  }
  cv_.notify_all();
}

int ClockService::BestServer(const Followed& f, Steady::time_point now) {
  int best = -1, best_stratum = std::numeric_limits<int>::max();
  for (const auto& [vehicle, p] : f.peers) {
    if (now - p.heard > std::chrono::duration<double>(kServerSilentS)) continue;
    if (p.stratum < best_stratum) {  // the map runs by vehicle: ties keep the lowest
      best = vehicle;
      best_stratum = p.stratum;
    }
  }
  return best;
}

void ClockService::Follow(int platoon, PlatoonClock* clock) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (own_ != nullptr) throw InvalidArgument("an agent follows the clock of its own platoon alone");
  followed_[platoon].clock = clock;
}

bool ClockService::WaitSynced(int platoon, Steady::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto it = followed_.find(platoon);
  if (it == followed_.end()) return false;
  PlatoonClock* clock = it->second.clock;
  while (!clock->synced()) {
    if (ShutdownRequested() || Steady::now() >= deadline) return false;
    cv_.wait_until(lock, std::min(deadline, Steady::now() + std::chrono::milliseconds(100)));
  }
  return true;
}

std::vector<PeerClock> ClockService::Peers(int platoon) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<PeerClock> out;
  const auto it = followed_.find(platoon);
  if (it == followed_.end()) return out;
  const auto now = Steady::now();
  for (const auto& [vehicle, p] : it->second.peers) {
    if (now - p.heard <= std::chrono::duration<double>(kServerSilentS)) out.push_back(p);
  }
  return out;
}

}  // namespace fdi::services
