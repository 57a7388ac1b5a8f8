#pragma once

#include <Eigen/Dense>
#include <vector>

#include "fdi/geometric/residual_generator_design.hpp"

namespace fdi::geometric {

/// The run-time filters of a discrete residual bank (DESIGN §4), all channels stepped together.
/// With y_k = z_k − c_z, for every feasible channel j
///
///   r_j,k = c_j (M_j w_j,k − H_j y_k),   w_j,k+1 = F_j w_j,k − Kz_j y_k + QΓ_O,j O_k + QΨ_j e_k,
///
/// started consistently at w_j,0 = pinv(M_j) H_j y_0 (r_j,0 = 0). Infeasible channels output
/// NaN. The matrices of the channels are stacked, so one step is four matrix–vector products
/// plus the small per-channel blocks; Step and Reset allocate nothing.
class ResidualBank {
 public:
  /// Copies the run-time matrices of every channel of `design`.
  /// @throws fdi::InvalidArgument if the design is continuous (period_s = 0): a continuous design
  ///         is for analysis; discretising it afterwards would leak 10⁻³ of each fault into the
  ///         other residuals (DESIGN §4).
  explicit ResidualBank(const ResidualBankDesign& design);

  /// Consistent start from the first spacings z0 (p): r = 0 for a fault-free z0.
  /// @throws fdi::InvalidArgument on a size mismatch.
  void Reset(const Eigen::Ref<const Eigen::VectorXd>& z0);

  /// One sample: residuals r_k (one per channel, NaN for an infeasible one) from z_k (p raw
  /// spacings), O_k (m measured inputs) and e_k (n exogenous inputs), then advances the state.
  /// The first Step after construction starts consistently from z_k.
  /// @throws fdi::InvalidArgument on a size mismatch (checked before anything is changed).
  void Step(const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Ref<const Eigen::VectorXd>& O,
            const Eigen::Ref<const Eigen::VectorXd>& e, Eigen::Ref<Eigen::VectorXd> r);

  int channels() const { return static_cast<int>(blocks_.size()); }
  bool started() const { return started_; }
  /// Stacked filter state (Σ_j q_j over the feasible channels).
  const Eigen::VectorXd& state() const { return w_; }

  /// The mutable state for pipeline::SavePipelineState: the filter state w, whether it has
  /// started, and the work vectors of the last step (the matrices come from the design).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(y_, hy_, drive_, rho_, w_, w_next_, started_);
  }

 private:
  struct Block {
    bool feasible = false;
    Eigen::Index w_offset = 0, q = 0;      // rows in the stacked state
    Eigen::Index rho_offset = 0, rho = 0;  // rows in the stacked H y
    Eigen::MatrixXd F, M;
    Eigen::RowVectorXd c;
  };
  void CheckSizes(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Index o, Eigen::Index e,
                  Eigen::Index r) const;

  std::vector<Block> blocks_;
  Eigen::VectorXd c_z_;
  Eigen::MatrixXd Kz_, QGammaO_, QPsi_, H_, start_;  // stacked over feasible channels
  Eigen::VectorXd y_, hy_, drive_, rho_, w_, w_next_;
  bool started_ = false;
};

/// The run-time filter of one channel: step(z, O, e) returns r_j. Allocation-free.
class ResidualGenerator {
 public:
  /// @throws fdi::InvalidArgument if the design is continuous, `channel` is out of range or the
  ///         channel is infeasible (the message carries its reason).
  ResidualGenerator(const ResidualBankDesign& design, int channel);

  void Reset(const Eigen::Ref<const Eigen::VectorXd>& z0) { bank_.Reset(z0); }
  /// r_j,k; see ResidualBank::Step.
  double Step(const Eigen::Ref<const Eigen::VectorXd>& z,
              const Eigen::Ref<const Eigen::VectorXd>& O,
              const Eigen::Ref<const Eigen::VectorXd>& e);
  const Eigen::VectorXd& state() const { return bank_.state(); }

  /// The mutable state for pipeline::SavePipelineState (see ResidualBank::SerializeState).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(bank_, r_);
  }

 private:
  static ResidualBankDesign OneChannel(const ResidualBankDesign& design, int channel);
  ResidualBank bank_;
  Eigen::VectorXd r_;
};

}  // namespace fdi::geometric
