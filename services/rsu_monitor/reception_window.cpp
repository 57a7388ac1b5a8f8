#include "reception_window.hpp"

#include <algorithm>
#include <cmath>

#include "fdi/common/error.hpp"

namespace fdi::services {

ReceptionWindow::ReceptionWindow(int vehicles, std::size_t window_ticks, double enter_fraction,
                                 double leave_fraction)
    : window_(window_ticks), arrived_(static_cast<std::size_t>(std::max(vehicles, 0)), 0) {
  if (vehicles < 1 || window_ticks < 1 || !(enter_fraction > 0.0 && enter_fraction <= 1.0) ||
      !(leave_fraction >= 0.0 && leave_fraction <= enter_fraction)) {
    throw InvalidArgument(
        "ReceptionWindow: needs ≥ 1 vehicle, ≥ 1 tick and fractions 0 ≤ leave ≤ enter ≤ 1, "
        "enter > 0");
  }
  const auto w = static_cast<double>(window_);
  enter_arrived_ = static_cast<std::size_t>(std::ceil(enter_fraction * w));
  leave_arrived_ = static_cast<std::size_t>(std::ceil(leave_fraction * w));
  ring_.assign(window_, std::vector<char>(arrived_.size(), 0));
  good_.assign(arrived_.size(), 0);
}

void ReceptionWindow::Add(const std::vector<char>& have) {
  std::vector<char>& slot = ring_[next_];
  for (std::size_t v = 0; v < arrived_.size(); ++v) {
    if (size_ == window_ && slot[v]) --arrived_[v];
    slot[v] = v < have.size() && have[v] ? 1 : 0;
    if (slot[v]) ++arrived_[v];
  }
  next_ = (next_ + 1) % window_;
  if (size_ < window_) ++size_;
  for (std::size_t v = 0; v < arrived_.size(); ++v) {
    if (!good_[v] && size_ == window_ && arrived_[v] >= enter_arrived_) good_[v] = 1;
    if (good_[v] && arrived_[v] < leave_arrived_) good_[v] = 0;
  }
}

void ReceptionWindow::Clear() {
  for (std::vector<char>& slot : ring_) slot.assign(slot.size(), 0);
  arrived_.assign(arrived_.size(), 0);
  good_.assign(good_.size(), 0);
  next_ = size_ = 0;
}

bool ReceptionWindow::Good(int v) const {
  if (v < 0 || static_cast<std::size_t>(v) >= arrived_.size()) return false;
  return good_[static_cast<std::size_t>(v)] != 0;
}

bool ReceptionWindow::AllGood() const {
  for (std::size_t v = 0; v < arrived_.size(); ++v) {
    if (!Good(static_cast<int>(v))) return false;
  }
  return true;
}

double ReceptionWindow::Fraction(int v) const {
  if (v < 0 || static_cast<std::size_t>(v) >= arrived_.size() || size_ == 0) return 0.0;
  return static_cast<double>(arrived_[static_cast<std::size_t>(v)]) / static_cast<double>(size_);
}

}  // namespace fdi::services
