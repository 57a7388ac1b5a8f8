#include "radio_link.hpp"

#include <cmath>

namespace fdi::lab {

RadioParams RadioOf(const scenario::RadioSetting& setting) {
  RadioParams p = RadioPreset(setting.preset);
  if (setting.shadowing_db) p.shadowing_db = *setting.shadowing_db;
  if (setting.range_m) SetRange(&p, *setting.range_m);
  return p;
}

RadioLink::RadioLink(RadioParams params, double rsu_x_m, double rsu_y_m, std::uint64_t seed,
                     std::uint64_t stream)
    : params_(std::move(params)),
      rsu_x_m_(rsu_x_m),
      rsu_y_m_(rsu_y_m),
      shadow_(params_.shadowing_db, params_.decorrelation_m, seed) {
  // The losses' stream apart from the shadowing's (which is `seed` itself).
  std::seed_seq s{seed, stream, std::uint64_t{1}};
  rng_.seed(s);
}

void RadioLink::MoveTo(const io::VehiclePosition& at) {
  at_ = at;
  distance_m_ = std::hypot(at.x_m - rsu_x_m_, at.y_m - rsu_y_m_);
  shadowing_db_ = shadow_.At(at.s_m);
  frame_ = Link(params_, distance_m_, shadowing_db_);
}

RadioLink::Verdict RadioLink::Send(int bytes) {
  if (!at_) return {};
  const LinkQuality q = Datagram(params_, frame_, bytes);
  Verdict v;
  v.loss = q.loss;
  v.lost = uniform_(rng_) < q.loss;
  v.delay_s = v.lost ? 0.0 : q.delay_s;
  return v;
}

}  // namespace fdi::lab
