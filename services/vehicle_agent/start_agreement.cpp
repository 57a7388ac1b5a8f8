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
                               Options options, FaultCommands& faults, PlatoonSchedule& schedule)
    : node_(node),
      waker_(waker),
      options_(std::move(options)),
      faults_(faults),
      schedule_(schedule) {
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
  writer_->write(&m);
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
      a.received_unix_ms = UnixMs();
      Merge(m);
      return a;
    }
    if (Clock::now() >= deadline || ShutdownRequested()) return std::nullopt;
    waker_.WaitUntil(deadline);
  }
}

StartAgreement::Clock::time_point StartAgreement::AgreeOnTickZero() {
  // Tick 0 at `unix_ms` (this host's clock): the schedule this agent follows from now on.
  const auto to_steady = [this](std::int64_t unix_ms) {
    schedule_.Follow(unix_ms, options_.run.time_scale);
    return Clock::now() + std::chrono::milliseconds(unix_ms - UnixMs());
  };
  if (options_.epoch_unix_ms) {
    spdlog::info("tick 0 at {} (Unix ms, --epoch)", *options_.epoch_unix_ms);
    Announce(*options_.epoch_unix_ms);
    return to_steady(*options_.epoch_unix_ms);
  }
  const auto timeout = SteadySeconds(options_.discovery_timeout_s);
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
    // their writers match; adopt their schedule instead of starting a new one.
    if (MatchedWriters(reader_) > 0) found = AwaitAnnouncement(Clock::now() + SteadySeconds(1.0));
    if (!found) {
      const std::int64_t epoch =
          UnixMs() + static_cast<std::int64_t>(std::llround(options_.start_lead_s * 1000.0));
      spdlog::info("tick 0 at {} (Unix ms, decided by this leader, {} s ahead)", epoch,
                   options_.start_lead_s);
      Announce(epoch);
      return to_steady(epoch);
    }
  } else {
    found = AwaitAnnouncement(Clock::now() + timeout);
  }
  if (!found) {
    if (ShutdownRequested()) return Clock::now();
    const std::int64_t epoch = UnixMs();
    spdlog::warn(
        "no tick 0 announced on {} within {} s (is vehicle 0's agent running?): "
        "starting on this agent's own clock at {}; agents that start apart leave "
        "incomplete frames (pass one --epoch to all on synchronised clocks)",
        kPlatoonStartTopic, options_.discovery_timeout_s, epoch);
    Announce(epoch);
    return to_steady(epoch);
  }
  const StartVerdict verdict = CheckStart(*found, options_.run, UnixMs());
  if (verdict.kind == StartVerdict::Kind::kRefuse) throw InvalidArgument(verdict.message);
  if (verdict.kind == StartVerdict::Kind::kAdoptWithWarning) spdlog::warn("{}", verdict.message);
  spdlog::info("tick 0 at {} (Unix ms, announced by vehicle {})", found->epoch_unix_ms,
               found->vehicle);
  Announce(found->epoch_unix_ms);
  return to_steady(found->epoch_unix_ms);
}

}  // namespace fdi::services
