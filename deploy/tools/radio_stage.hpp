#pragma once
// The distance-driven loss of one channel stage of the lab (netlab_delay --loss-model radio):
// a RadioLink moved to the position the vehicle's agent writes (fdi/io/position_file.hpp),
// read again at most every kRereadS, and a trace of what the link set and did.
//
// The trace (--trace FILE), a line per position of the vehicle (the agent writes one every
// 0.1 s of scenario time) at which datagrams passed:
//   unix_s t_s s_m distance_m shadowing_db snr_db set_loss packets dropped
// unix_s when the vehicle left that position; t_s, s_m its scenario time and arc length there;
// set_loss the mean over those datagrams of the loss the model gave each (so dropped/packets
// measures it). A placement turns what the agent wrote into where the link puts the vehicle
// (a motorway's road position at its time, MotorwayPlacement); the trace has the placed one.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include "radio_link.hpp"

namespace fdi::lab {

class RadioStage {
 public:
  static constexpr double kRereadS = 0.02;
  /// Where the link puts a vehicle whose agent wrote `written`.
  using Placement = std::function<io::VehiclePosition(const io::VehiclePosition& written)>;

  /// @throws fdi::InvalidArgument when the trace cannot be written.
  RadioStage(RadioLink link, std::string position_file,
             const std::optional<std::string>& trace_file, Placement place = {});
  ~RadioStage();
  RadioStage(const RadioStage&) = delete;
  RadioStage& operator=(const RadioStage&) = delete;

  /// The verdict for a datagram of `bytes` at wall time `now_s` (Unix seconds).
  RadioLink::Verdict Packet(double now_s, int bytes);

  std::uint64_t packets() const { return packets_; }
  std::uint64_t dropped() const { return dropped_; }
  const RadioLink& link() const { return link_; }
  /// "N datagrams, D dropped (P %), distance A..B m" for the stage's last line.
  std::string Summary() const;

 private:
  void Flush(double now_s);

  RadioLink link_;
  std::string position_file_;
  Placement place_;
  std::optional<io::VehiclePosition> written_;  // the last position read
  std::FILE* trace_ = nullptr;
  double next_read_s_ = 0.0, last_packet_s_ = 0.0;
  std::uint64_t packets_ = 0, dropped_ = 0;
  // The datagrams at the current position, for its trace line.
  std::uint64_t interval_packets_ = 0, interval_dropped_ = 0;
  double interval_set_loss_ = 0.0;
  double min_distance_m_ = -1.0, max_distance_m_ = -1.0;
};

}  // namespace fdi::lab
