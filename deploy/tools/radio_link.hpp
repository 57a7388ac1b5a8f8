#pragma once
// One vehicle's radio link to the roadside unit as the vehicle moves: the lab's distance-driven
// channel stage (services/tools/netlab_delay.cpp, --loss-model radio) asks it, per datagram,
// whether the datagram is lost and how long its retries delay it (radio_channel.hpp's model).
// The distance is the straight line from the vehicle's (x, y) to the RSU's; the shadowing is
// the road's at the vehicle's arc length (ShadowMap), so both directions of a link and every
// vehicle passing one place see the same shadow.
#include <cstdint>
#include <optional>
#include <random>

#include "fdi/io/position_file.hpp"
#include "fdi/scenario/radio_setting.hpp"
#include "radio_channel.hpp"

namespace fdi::lab {

/// The channel of a scenario's `radio` section: the preset with its range and shadowing set.
/// @throws fdi::InvalidArgument for an unknown preset or a range out of bounds.
RadioParams RadioOf(const scenario::RadioSetting& setting);

class RadioLink {
 public:
  /// `seed` draws the road's shadowing (the same for every link of one RSU); `stream` the
  /// losses of this link (one per direction and vehicle).
  RadioLink(RadioParams params, double rsu_x_m, double rsu_y_m, std::uint64_t seed,
            std::uint64_t stream);

  /// The vehicle is now at `at`.
  void MoveTo(const io::VehiclePosition& at);
  /// Whether MoveTo has been called: before, datagrams pass untouched.
  bool placed() const { return at_.has_value(); }

  struct Verdict {
    bool lost = false;
    double delay_s = 0.0;
    double loss = 0.0;  ///< The probability it was lost with.
  };
  /// One datagram of `bytes` at the current position.
  Verdict Send(int bytes);

  const RadioParams& params() const { return params_; }
  /// Of the current position (0 before MoveTo).
  double distance_m() const { return distance_m_; }
  double shadowing_db() const { return shadowing_db_; }
  const LinkQuality& frame() const { return frame_; }
  const std::optional<io::VehiclePosition>& position() const { return at_; }

 private:
  RadioParams params_;
  double rsu_x_m_, rsu_y_m_;
  ShadowMap shadow_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::optional<io::VehiclePosition> at_;
  double distance_m_ = 0.0, shadowing_db_ = 0.0;
  LinkQuality frame_;
};

}  // namespace fdi::lab
