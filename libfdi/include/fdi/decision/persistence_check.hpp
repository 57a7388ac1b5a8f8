#pragma once

#include "fdi/common/state_archive.hpp"

namespace fdi::decision {

/// Raise after `raise_samples` consecutive samples above the threshold; clear after
/// `clear_samples` consecutive samples below clear_fraction × threshold (hysteresis).
class PersistenceCheck {
 public:
  enum class Transition { kNone, kRaised, kCleared };

  PersistenceCheck() = default;
  PersistenceCheck(int raise_samples, int clear_samples)
      : raise_samples_(raise_samples), clear_samples_(clear_samples) {}

  /// @param above statistic > threshold.  @param below_clear statistic < clear threshold.
  Transition Update(bool above, bool below_clear) {
    if (!active_) {
      above_count_ = above ? above_count_ + 1 : 0;
      if (above_count_ >= raise_samples_) {
        active_ = true;
        below_count_ = 0;
        return Transition::kRaised;
      }
    } else {
      below_count_ = below_clear ? below_count_ + 1 : 0;
      if (below_count_ >= clear_samples_) {
        active_ = false;
        above_count_ = 0;
        return Transition::kCleared;
      }
    }
    return Transition::kNone;
  }

  /// Forgets the counts (not the state): used while the input is not trustworthy.
  void Hold() { above_count_ = below_count_ = 0; }
  bool active() const { return active_; }

  /// The mutable state for pipeline::SavePipelineState (the sample counts to raise and clear
  /// come from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(state::Count(above_count_, "persistence count above"),
       state::Count(below_count_, "persistence count below"), active_);
  }

 private:
  int raise_samples_ = 1, clear_samples_ = 1;
  int above_count_ = 0, below_count_ = 0;
  bool active_ = false;
};

}  // namespace fdi::decision
