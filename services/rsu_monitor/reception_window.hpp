#pragma once

#include <cstddef>
#include <vector>

namespace fdi::services {

/// How well one roadside unit receives each vehicle of a platoon: of the last `window_ticks`
/// frames it assembled, in how many each vehicle's sample arrived. A motorway's RSU says it
/// hears every vehicle (HandoverCoordinator's hears_all) only while each vehicle is received
/// well: from when its sample came in at least `enter_fraction` of the window's frames until it
/// comes in fewer than `leave_fraction` of them (a hysteresis). At the edge of a real radio's
/// coverage a vehicle is heard now and then — alive to the liveness check, yet many of its
/// samples lost — and an RSU that took the platoon there, or whose hearing came and went with
/// each fade, would hand the platoon back and forth. No DDS, no clock.
class ReceptionWindow {
 public:
  /// @throws fdi::InvalidArgument unless vehicles ≥ 1, window_ticks ≥ 1 and
  /// 0 ≤ leave_fraction ≤ enter_fraction ≤ 1, enter_fraction > 0.
  ReceptionWindow(int vehicles, std::size_t window_ticks, double enter_fraction,
                  double leave_fraction);

  /// One assembled frame: `have[v]` whether vehicle v's sample arrived.
  void Add(const std::vector<char>& have);
  /// Forgets every frame (the platoon's run restarted).
  void Clear();
  /// Vehicle v is received well: its samples arrived in at least enter_fraction of the last
  /// window_ticks frames at some point (not before window_ticks frames were added), and in at
  /// least leave_fraction of them ever since.
  bool Good(int v) const;
  bool AllGood() const;
  /// Of the frames in the window, the fraction with vehicle v's sample (0 with none).
  double Fraction(int v) const;

 private:
  std::size_t window_;
  std::size_t enter_arrived_, leave_arrived_;
  std::vector<char> good_;
  std::vector<std::vector<char>> ring_;  ///< [slot][vehicle]
  std::vector<std::size_t> arrived_;     ///< per vehicle, over the ring
  std::size_t next_ = 0, size_ = 0;
};

}  // namespace fdi::services
