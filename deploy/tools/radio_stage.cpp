#include "radio_stage.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "fdi/common/error.hpp"

namespace fdi::lab {

RadioStage::RadioStage(RadioLink link, std::string position_file,
                       const std::optional<std::string>& trace_file, Placement place)
    : link_(std::move(link)), position_file_(std::move(position_file)), place_(std::move(place)) {
  if (trace_file) {
    // Appended to: a stage restarted (its pair's settings changed) goes on with its trace.
    trace_ = std::fopen(trace_file->c_str(), "a");
    if (trace_ == nullptr) {
      throw InvalidArgument("cannot write the radio trace " + *trace_file + ": " +
                            std::strerror(errno));
    }
    std::fseek(trace_, 0, SEEK_END);
    if (std::ftell(trace_) == 0) {
      std::fprintf(trace_,
                   "# unix_s t_s s_m distance_m shadowing_db snr_db set_loss packets dropped\n");
      std::fflush(trace_);
    }
  }
}

RadioStage::~RadioStage() {
  if (trace_ != nullptr) {
    Flush(last_packet_s_);
    std::fclose(trace_);
  }
}

RadioLink::Verdict RadioStage::Packet(double now_s, int bytes) {
  if (now_s >= next_read_s_) {
    next_read_s_ = now_s + kRereadS;
    if (const auto at = io::ReadPositionFile(position_file_)) {
      if (!written_ || written_->t_s != at->t_s || written_->s_m != at->s_m) {
        if (trace_ != nullptr) Flush(now_s);  // the line of the position it leaves
        written_ = *at;
        link_.MoveTo(place_ ? place_(*at) : *at);
      }
    }
  }
  const RadioLink::Verdict v = link_.Send(bytes);
  if (!link_.placed()) return v;
  last_packet_s_ = now_s;
  ++packets_;
  ++interval_packets_;
  if (v.lost) {
    ++dropped_;
    ++interval_dropped_;
  }
  interval_set_loss_ += v.loss;
  const double d = link_.distance_m();
  min_distance_m_ = min_distance_m_ < 0 ? d : std::min(min_distance_m_, d);
  max_distance_m_ = std::max(max_distance_m_, d);
  return v;
}

void RadioStage::Flush(double now_s) {
  if (interval_packets_ > 0) {
    const io::VehiclePosition& at = *link_.position();
    std::fprintf(trace_, "%.3f %.3f %.3f %.3f %.3f %.3f %.6f %llu %llu\n", now_s, at.t_s, at.s_m,
                 link_.distance_m(), link_.shadowing_db(), link_.frame().snr_db,
                 interval_set_loss_ / static_cast<double>(interval_packets_),
                 static_cast<unsigned long long>(interval_packets_),
                 static_cast<unsigned long long>(interval_dropped_));
    std::fflush(trace_);
  }
  interval_packets_ = interval_dropped_ = 0;
  interval_set_loss_ = 0.0;
}

std::string RadioStage::Summary() const {
  char buffer[160];
  std::snprintf(
      buffer, sizeof buffer, "%llu datagrams, %llu dropped (%.2f %%), distance %.1f..%.1f m",
      static_cast<unsigned long long>(packets_), static_cast<unsigned long long>(dropped_),
      packets_ > 0 ? 100.0 * static_cast<double>(dropped_) / packets_ : 0.0,
      std::max(0.0, min_distance_m_), std::max(0.0, max_distance_m_));
  return buffer;
}

}  // namespace fdi::lab
