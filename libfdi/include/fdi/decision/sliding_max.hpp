#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fdi/common/state_archive.hpp"

namespace fdi::decision {

/// Maximum of the last `window` values pushed, in O(1) amortised per push with a monotonic
/// deque kept in a fixed ring (no allocation after construction).
class SlidingMax {
 public:
  explicit SlidingMax(int window = 1) : window_(window < 1 ? 1 : window), ring_(window_ + 1) {}

  double Push(double x) {
    // Drop smaller values from the back: they can never be the maximum again.
    while (size_ > 0 && ring_[Back()].value <= x) --size_;
    ring_[(head_ + size_) % ring_.size()] = {count_, x};
    ++size_;
    // Drop the front if it has left the window.
    if (ring_[head_].index <= count_ - window_) {
      head_ = (head_ + 1) % ring_.size();
      --size_;
    }
    ++count_;
    return ring_[head_].value;
  }
  double max() const { return size_ > 0 ? ring_[head_].value : 0.0; }

  /// The mutable state for pipeline::SavePipelineState (the window comes from the constructor,
  /// and with it the ring's length).
  template <class Archive>
  void SerializeState(Archive& ar) {
    const auto last = static_cast<long long>(ring_.size()) - 1;
    ar(ring_, state::InRange(head_, 0, last, "sliding max head"),
       state::InRange(size_, 0, last, "sliding max size"),
       state::Count(count_, "sliding max count"));
  }

 private:
  struct Entry {
    std::int64_t index;
    double value;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(index, value);
    }
  };
  size_t Back() const { return (head_ + size_ - 1) % ring_.size(); }

  std::int64_t window_;
  std::vector<Entry> ring_;
  size_t head_ = 0, size_ = 0;
  std::int64_t count_ = 0;
};

}  // namespace fdi::decision
