#pragma once

#include <cstddef>
#include <vector>

namespace fdi::services {

/// How well one roadside unit receives each vehicle of a platoon: of the last `window_ticks`
/// frames it assembled, in how many each vehicle's sample arrived. A motorway's RSU says it
/// hears every vehicle (HandoverCoordinator's hears_all) only while each vehicle's sample came in
/// at least `min_fraction` of them: at the edge of a real radio's coverage a vehicle is heard now
/// and then — alive to the liveness check, yet most of its samples lost — and an RSU that took
/// the platoon there would raise its communication alarms as the losses went on. No DDS, no clock.
class ReceptionWindow {
 public:
  ReceptionWindow(int vehicles, std::size_t window_ticks, double min_fraction);

  /// One assembled frame: `have[v]` whether vehicle v's sample arrived.
  void Add(const std::vector<char>& have);
  /// Forgets every frame (the platoon's run restarted).
  void Clear();
  /// Vehicle v's samples arrived in at least min_fraction of the last window_ticks frames
  /// (false until window_ticks frames were added).
  bool Good(int v) const;
  bool AllGood() const;
  /// Of the frames in the window, the fraction with vehicle v's sample (0 with none).
  double Fraction(int v) const;

 private:
  std::size_t window_;
  std::size_t min_arrived_;
  std::vector<std::vector<char>> ring_;  ///< [slot][vehicle]
  std::vector<std::size_t> arrived_;     ///< per vehicle, over the ring
  std::size_t next_ = 0, size_ = 0;
};

}  // namespace fdi::services
