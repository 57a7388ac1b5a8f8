#include "start_agreement.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fdi/common/error.hpp"
#include "fdi/services/runtime.hpp"
#include "fdi/services/steady_seconds.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

StartAgreement::StartAgreement(DdsNode& node, DataWaker& reader_events, Waker& waker,
                               Options options, FaultCommands& faults, PlatoonSchedule& schedule,
                               PlatoonClock& clock, ClockService& clocks)
    : node_(node),
      waker_(waker),
      options_(std::move(options)),
      faults_(faults),
      schedule_(schedule),
      clock_(clock),
      clocks_(clocks) {
  topic_ = node_.topic<msg::PlatoonStartPubSubType>(kPlatoonStartTopic);
  reader_ = node_.CreateReader(topic_, PlatoonStartReaderQos(), &reader_events);
  if (options_.vehicle == 0) writer_ = node_.CreateWriter(topic_, PlatoonStartWriterQos());
}

bool StartAgreement::FromAnotherAgent(const msg::PlatoonStart& m, bool valid) const {
  return valid && static_cast<int>(m.platoon_id()) == options_.platoon &&
         static_cast<int>(m.vehicle_id()) != options_.vehicle;
}

void StartAgreement::Announce(std::int64_t epoch_unix_ms) {
  if (writer_ == nullptr) writer_ = node_.CreateWriter(topic_, PlatoonStartWriterQos());
  msg::PlatoonStart m;
  m.platoon_id(static_cast<std::uint32_t>(options_.platoon));
  m.vehicle_id(static_cast<std::uint32_t>(options_.vehicle));
  m.epoch_unix_ms(epoch_unix_ms);
  m.time_scale(options_.run.time_scale);
  m.ticks(options_.run.ticks);
  ToMessage(faults_.log(), &m);
  announced_epoch_ms_ = epoch_unix_ms;
  WriteInPlatoonTime(writer_, &m, clock_);
}

void StartAgreement::FaultLogGrew() {
  if (announced_epoch_ms_) Announce(*announced_epoch_ms_);
}

void StartAgreement::Merge(const msg::PlatoonStart& m) {
  // Every agent holds the whole log: it outlives the agent that applied a command.
  if (faults_.Merge(m)) FaultLogGrew();
}

void StartAgreement::DrainAnnouncements() {
  msg::PlatoonStart m;
  SampleInfo info;
  while (reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (FromAnotherAgent(m, info.valid_data)) Merge(m);
  }
}

std::optional<StartAnnouncement> StartAgreement::AwaitAnnouncement(Clock::time_point deadline) {
  msg::PlatoonStart m;
  SampleInfo info;
  for (;;) {
    while (reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!FromAnotherAgent(m, info.valid_data)) continue;
      StartAnnouncement a;
      a.vehicle = static_cast<int>(m.vehicle_id());
      a.epoch_unix_ms = m.epoch_unix_ms();
      a.time_scale = m.time_scale();
      a.ticks = m.ticks();
      a.source_unix_ms = static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1000 +
                         info.source_timestamp.nanosec() / 1000000;
      // When it arrived (it may be taken much later, once the platoon clock is known), in the
      // platoon clock: the host's reception time less the host's offset.
      const std::int64_t received_ms =
          static_cast<std::int64_t>(info.reception_timestamp.seconds()) * 1000 +
          info.reception_timestamp.nanosec() / 1000000;
      a.received_unix_ms =
          info.reception_timestamp.seconds() > 0 && clock_.synced()
              ? received_ms - static_cast<std::int64_t>(std::llround(1e-6 * clock_.HostOffsetNs()))
              : clock_.NowMsOrRealtime();
      Merge(m);
      return a;
    }
    if (Clock::now() >= deadline || ShutdownRequested()) return std::nullopt;
    waker_.WaitUntil(deadline);
  }
}

void StartAgreement::FollowPlatoonClock(Clock::time_point deadline, const char* why_own) {
  if (!clocks_.WaitSynced(options_.platoon, deadline)) {
    if (ShutdownRequested()) return;
    spdlog::warn("{}: this agent keeps the platoon clock on its own host's clock", why_own);
    clock_.Keep();
    return;
  }
  const double offset_ns = clock_.HostOffsetNs();
  spdlog::info(
      "platoon clock: from vehicle {}'s agent (stratum {}), ±{:.3f} ms, round trip {:.3f} ms; "
      "this host's clock is {:+.3f} ms off it",
      clock_.server(), clock_.stratum() - 1, 1e-6 * clock_.uncertainty_ns(),
      1e-6 * clock_.round_trip_ns(), 1e-6 * offset_ns);
  if (const auto why = WhyHostClockRefused(offset_ns, clock_.uncertainty_ns(), clock_.server())) {
    throw InvalidArgument(*why);
  }
}

bool StartAgreement::Adopt(std::int64_t epoch_unix_ms) {
  schedule_.Follow(epoch_unix_ms, options_.run.time_scale);
  return !ShutdownRequested();
}

bool StartAgreement::AgreeOnTickZero() {
  const auto timeout = SteadySeconds(options_.discovery_timeout_s);
  if (options_.epoch_unix_ms) {
    // An --epoch is a time of the platoon clock, which vehicle 0 keeps.
    if (options_.vehicle == 0) {
      clock_.Keep();
    } else {
      FollowPlatoonClock(Clock::now() + timeout, "no platoon clock within the discovery timeout");
    }
    spdlog::info("tick 0 at {} (Unix ms of the platoon clock, --epoch)", *options_.epoch_unix_ms);
    Announce(*options_.epoch_unix_ms);
    return Adopt(*options_.epoch_unix_ms);
  }
  const int others = options_.vehicles - 1;
  std::optional<StartAnnouncement> found;
  if (options_.vehicle == 0) {
    if (!WaitForMatch(writer_, others, timeout)) {
      spdlog::warn(
          "only {} of the other {} agents matched within {} s: deciding tick 0 anyway "
          "(the others join late)",
          MatchedReaders(writer_), others, options_.discovery_timeout_s);
    }
    // Agents already running (this agent restarted): their announcements arrive right after
    // their writers match; adopt their schedule, and their platoon clock, instead of starting
    // new ones.
    if (MatchedWriters(reader_) > 0) found = AwaitAnnouncement(Clock::now() + SteadySeconds(1.0));
    if (!found) {
      clock_.Keep();
      const std::int64_t epoch =
          clock_.NowMsOrRealtime() +
          static_cast<std::int64_t>(std::llround(options_.start_lead_s * 1000.0));
      spdlog::info(
          "tick 0 at {} (Unix ms, decided by this leader, {} s ahead; it keeps the platoon clock)",
          epoch, options_.start_lead_s);
      Announce(epoch);
      return Adopt(epoch);
    }
    FollowPlatoonClock(Clock::now() + timeout, "the running platoon's agents gave no clock");
  } else {
    FollowPlatoonClock(Clock::now() + timeout, "no platoon clock within the discovery timeout");
    found = AwaitAnnouncement(Clock::now() + (clock_.keeper() ? SteadySeconds(1.0) : timeout));
  }
  if (ShutdownRequested()) return false;
  if (!found) {
    if (!clock_.keeper()) clock_.Keep();
    const std::int64_t epoch = clock_.NowMsOrRealtime();
    spdlog::warn(
        "no tick 0 announced on {} within {} s (is vehicle 0's agent running?): "
        "starting on this agent's own clock at {}; agents that start apart leave "
        "incomplete frames (pass one --epoch to all)",
        kPlatoonStartTopic, options_.discovery_timeout_s, epoch);
    Announce(epoch);
    return Adopt(epoch);
  }
  const StartVerdict verdict = CheckStart(*found, options_.run, clock_.NowMsOrRealtime());
  if (verdict.kind == StartVerdict::Kind::kRefuse) throw InvalidArgument(verdict.message);
  if (verdict.kind == StartVerdict::Kind::kAdoptWithWarning) spdlog::warn("{}", verdict.message);
  spdlog::info("tick 0 at {} (Unix ms of the platoon clock, announced by vehicle {})",
               found->epoch_unix_ms, found->vehicle);
  Announce(found->epoch_unix_ms);
  return Adopt(found->epoch_unix_ms);
}

}  // namespace fdi::services
