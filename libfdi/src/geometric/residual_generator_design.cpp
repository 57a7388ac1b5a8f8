#include "fdi/geometric/residual_generator_design.hpp"

#include <cmath>
#include <sstream>

#include "fdi/common/error.hpp"
#include "fdi/geometric/conditioned_invariant.hpp"
#include "fdi/geometric/unobservability_subspace.hpp"
#include "fdi/geometric/zero_order_hold.hpp"
#include "internal.hpp"

namespace fdi::geometric {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

// Orthonormal basis of the orthogonal complement of Im U inside Im V, for U ⊆ V (both
// orthonormal): the complement of U's coordinates VᵀU in R^{dim V}, mapped back by V.
Eigen::MatrixXd RelativeComplement(const Eigen::MatrixXd& V, const Eigen::MatrixXd& U) {
  if (U.cols() == 0) return V;
  return V * Complement(V.transpose() * U);
}

// Designs one channel; `design` holds the design system.
void DesignChannel(const ResidualBankDesign& design, const Eigen::MatrixXd& L_unit, int j,
                   const ResidualDesignOptions& options, ChannelDesign* ch) {
  const Eigen::MatrixXd& A = design.state_matrix;
  const Eigen::MatrixXd& C = design.plant.C;
  const Eigen::Index n = A.rows(), p = C.rows(), f = L_unit.cols();
  const RankOptions& rank = options.subspace.rank;
  ch->channel = j;

  // Γ: every other channel of the bank.
  Eigen::MatrixXd Gamma(n, f - 1);
  for (Eigen::Index i = 0, c = 0; i < f; ++i) {
    if (i != j) Gamma.col(c++) = L_unit.col(i);
  }
  ch->W = ConditionedInvariantGivenKernel(A, design.K0, Gamma, options.subspace);
  ch->S = UnobservabilitySubspaceGivenKernel(A, design.K0, ch->W.basis, options.subspace);
  const Eigen::MatrixXd& S = ch->S.basis;
  const Eigen::Index s = S.cols();

  // Theorem 1: S* ∩ Im L_j = 0 and S* ≠ Rⁿ.
  const Eigen::MatrixXd in_s = Intersection(S, L_unit.col(j), rank, &ch->theorem1);
  if (!ch->W.converged || !ch->S.converged) {
    ch->status = ChannelStatus::kNotIsolable;
    ch->reason = "Algorithm 1 or 2 did not settle within the iteration limit";
    return;
  }
  if (s == n) {
    ch->status = ChannelStatus::kNotIsolable;
    ch->reason = "Theorem 1 fails: S* = R^" + std::to_string(n) +
                 " (decoupling the other channels hides every output)";
    return;
  }
  if (in_s.cols() > 0) {
    ch->status = ChannelStatus::kNotIsolable;
    ch->reason = "Theorem 1 fails: Im L_" + std::to_string(j) +
                 " lies in S* (sine of its angle to S* = " + Num(ch->theorem1.largest_dropped) +
                 ")";
    return;
  }

  // Friend (DESIGN §4): V1 = S ∩ Ker C, V2 its complement in S; D0 = −(I − SSᵀ) A V2 pinv(C V2).
  const Eigen::MatrixXd V1 = Intersection(S, design.K0, rank);
  const Eigen::MatrixXd V2 = RelativeComplement(S, V1);
  Eigen::MatrixXd U_cs(p, 0);  // orthonormal basis of C S* = C V2
  if (V2.cols() > 0) {
    Eigen::BDCSVD<Eigen::MatrixXd> svd(C * V2, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const RankDecision d = internal::DecideRank(svd.singularValues(), 0.0, rank.tolerance);
    const int r = d.rank;
    U_cs = svd.matrixU().leftCols(r);
    const Eigen::MatrixXd pinv = svd.matrixV().leftCols(r) *
                                 svd.singularValues().head(r).cwiseInverse().asDiagonal() *
                                 U_cs.transpose();
    Eigen::MatrixXd AV2 = A * V2;
    AV2 -= S * (S.transpose() * AV2);
    ch->D0 = -AV2 * pinv;
  } else {
    ch->D0 = Eigen::MatrixXd::Zero(n, p);
  }
  Eigen::MatrixXd E = (A + ch->D0 * C) * S;
  E -= S * (S.transpose() * E);
  ch->friend_residual = (s > 0 ? E.norm() : 0.0) / std::max(1.0, A.norm());
  if (!(ch->friend_residual <= options.friend_tolerance)) {
    ch->status = ChannelStatus::kFriendCheckFailed;
    ch->reason = "the friend check fails: |(I - SS')(A + D0 C) S| = " + Num(ch->friend_residual) +
                 " > " + Num(options.friend_tolerance);
    return;
  }

  // H = null((CS)ᵀ)ᵀ, Q = null(Sᵀ)ᵀ, M = H C Qᵀ, A0 = Q (A + D0 C) Qᵀ.
  ch->H = Complement(U_cs).transpose();
  ch->Q = Complement(S).transpose();
  ch->M = ch->H * C * ch->Q.transpose();
  ch->A0 = ch->Q * (A + ch->D0 * C) * ch->Q.transpose();
  const Eigen::Index q = ch->Q.rows();
  ch->Q_Gamma_O = ch->Q * design.input_matrix;
  ch->Q_Psi = ch->Q * design.exogenous_matrix;
  ch->Q_Gamma_f = ch->Q * design.fault_matrix.col(j);

  ch->unobservable = UnobservableSubspace(ch->A0, ch->M, options.subspace);
  if (ch->unobservable.dimension() > 0) {
    ch->status = ChannelStatus::kUnobservableQuotient;
    ch->reason = "(M, A0) is not observable: an unobservable subspace of dimension " +
                 std::to_string(ch->unobservable.dimension()) + " of " + std::to_string(q);
    return;
  }

  // Poles of F: λ (continuous) or e^{λT} (discrete).
  std::vector<std::complex<double>> asked;
  if (options.poles.size() == 1) {
    asked.assign(q, options.poles[0]);
  } else if (static_cast<Eigen::Index>(options.poles.size()) == q) {
    asked = options.poles;
  } else {
    ch->status = ChannelStatus::kPolePlacementFailed;
    ch->reason = std::to_string(options.poles.size()) + " poles were given, the quotient has " +
                 std::to_string(q) + " states";
    return;
  }
  if (design.discrete()) {
    for (auto& z : asked) z = std::exp(z * design.period_s);
  }
  ch->placement = PlaceObserverPoles(ch->A0, ch->M, asked, options.placement);
  if (!ch->placement.ok()) {
    ch->status = ChannelStatus::kPolePlacementFailed;
    ch->reason = "pole placement failed: " + ch->placement.message;
    return;
  }
  ch->D1 = ch->placement.gain;
  ch->F = ch->A0 + ch->D1 * ch->M;
  ch->Kz = ch->Q * ch->D0 + ch->D1 * ch->H;
  {
    // Consistent start w_0 = pinv(M) H y_0, the pseudo-inverse with the same rank rule.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(ch->M, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const int r = internal::DecideRank(svd.singularValues(), 0.0, rank.tolerance).rank;
    ch->start = svd.matrixV().leftCols(r) *
                svd.singularValues().head(r).cwiseInverse().asDiagonal() *
                svd.matrixU().leftCols(r).transpose() * ch->H;
  }

  // DC normalisation. Error ε = w − Qx: ε̇ = Fε − Q L_j f gives ρ = M w − H y = M ε →
  // g = M F⁻¹ Q L_j; ε⁺ = Fε − QΨL_j f gives g = −M (I − F)⁻¹ Q Ψ L_j.
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q, q);
  const Eigen::MatrixXd Fdc = design.discrete() ? Eigen::MatrixXd(I - ch->F) : ch->F;
  const Eigen::MatrixXd Fdc_inv = Fdc.partialPivLu().inverse();
  Eigen::VectorXd g = ch->M * (Fdc_inv * ch->Q_Gamma_f);
  if (design.discrete()) g = -g;
  ch->raw_dc_gain = g.norm();
  const double scale = ch->M.norm() * Fdc_inv.norm() * ch->Q_Gamma_f.norm();
  if (ch->raw_dc_gain > options.dc_gain_tolerance * scale) {
    ch->c = g.transpose() / g.squaredNorm();
    ch->status = ChannelStatus::kOk;
    ch->reason = "isolable: Theorem 1 holds (sine of the angle between L_j and S* = " +
                 Num(ch->theorem1.smallest_kept) + "), (M, A0) observable, poles placed";
    return;
  }
  // Zero DC gain: normalise by the first nonzero Markov parameter h_k = −M F^k Q Γ_f instead,
  // so that the residual still has unit gain where it first responds.
  Eigen::MatrixXd Fk = I;
  for (Eigen::Index k = 0; k < q; ++k) {
    const Eigen::VectorXd h = -ch->M * (Fk * ch->Q_Gamma_f);
    if (h.norm() > options.dc_gain_tolerance * ch->M.norm() * Fk.norm() * ch->Q_Gamma_f.norm()) {
      ch->c = h.transpose() / h.squaredNorm();
      ch->status = ChannelStatus::kZeroDcGain;
      ch->reason = "zero DC gain (|g| = " + Num(ch->raw_dc_gain) +
                   "): a constant fault of this channel is seen only transiently; normalised by "
                   "Markov parameter " +
                   std::to_string(k);
      return;
    }
    Fk = ch->F * Fk;
  }
  ch->status = ChannelStatus::kUnobservableQuotient;
  ch->reason = "every Markov parameter of the channel's own fault is zero";
}

}  // namespace

const char* ToString(ChannelStatus status) {
  switch (status) {
    case ChannelStatus::kOk:
      return "ok";
    case ChannelStatus::kZeroDcGain:
      return "zero_dc_gain";
    case ChannelStatus::kNotIsolable:
      return "not_isolable";
    case ChannelStatus::kUnobservableQuotient:
      return "unobservable_quotient";
    case ChannelStatus::kPolePlacementFailed:
      return "pole_placement_failed";
    case ChannelStatus::kFriendCheckFailed:
      return "friend_check_failed";
  }
  return "unknown";
}

void ResidualDesignOptions::Validate() const {
  if (!(std::isfinite(period_s) && period_s >= 0.0)) {
    throw InvalidArgument("ResidualDesignOptions.period_s must be finite and >= 0 (got " +
                          std::to_string(period_s) + ")");
  }
  if (poles.empty()) throw InvalidArgument("ResidualDesignOptions.poles must not be empty");
  for (const auto& p : poles) {
    if (!(std::isfinite(p.real()) && std::isfinite(p.imag()) && p.real() < 0.0)) {
      std::ostringstream os;
      os << "ResidualDesignOptions.poles must be finite with a negative real part (got " << p
         << ")";
      throw InvalidArgument(os.str());
    }
  }
  subspace.rank.Validate();
  placement.rank.Validate();
  if (!(friend_tolerance > 0.0)) {
    throw InvalidArgument("ResidualDesignOptions.friend_tolerance must be positive");
  }
  if (!(dc_gain_tolerance > 0.0 && dc_gain_tolerance < 1.0)) {
    throw InvalidArgument("ResidualDesignOptions.dc_gain_tolerance must be in (0, 1)");
  }
}

int ResidualBankDesign::feasible_channels() const {
  int k = 0;
  for (const auto& c : channels) k += c.feasible() ? 1 : 0;
  return k;
}

ResidualBankDesign DesignResidualBank(const LinearPlant& plant, const Eigen::MatrixXd& L,
                                      const ResidualDesignOptions& options) {
  options.Validate();
  internal::RequireSystem(plant.A, plant.C, L, "DesignResidualBank");
  internal::RequireRows(plant.B, plant.A.rows(), "DesignResidualBank (B)");
  internal::RequireFinite(plant.B, "DesignResidualBank (B)");
  const Eigen::Index n = plant.A.rows(), p = plant.C.rows();
  if (plant.c_z.size() != 0 && plant.c_z.size() != p) {
    throw InvalidArgument("DesignResidualBank: c_z must have " + std::to_string(p) +
                          " entries or none");
  }
  if (L.cols() < 1) throw InvalidArgument("DesignResidualBank: L needs at least one column");

  ResidualBankDesign design;
  design.plant = plant;
  design.L = L;
  design.period_s = options.period_s;
  design.c_z = plant.c_z.size() == p ? plant.c_z : Eigen::VectorXd::Zero(p);
  if (design.discrete()) {
    const ZeroOrderHold zoh = DiscretizeZeroOrderHold(plant.A, options.period_s);
    design.state_matrix = zoh.Phi;
    design.exogenous_matrix = zoh.Psi;
    design.input_matrix = zoh.Psi * plant.B;
    design.fault_matrix = zoh.Psi * L;
  } else {
    design.state_matrix = plant.A;
    design.exogenous_matrix = Eigen::MatrixXd::Identity(n, n);
    design.input_matrix = plant.B;
    design.fault_matrix = L;
  }
  // Subspaces do not depend on the columns' lengths; normalise them (DESIGN §4).
  Eigen::MatrixXd L_unit = design.fault_matrix;
  for (Eigen::Index i = 0; i < L_unit.cols(); ++i) {
    const double norm = L_unit.col(i).norm();
    if (!(norm > 0.0)) {
      throw InvalidArgument("DesignResidualBank: column " + std::to_string(i) + " of L is zero");
    }
    L_unit.col(i) /= norm;
  }
  design.K0 = Null(plant.C, options.subspace.rank);
  design.channels.resize(L.cols());
  for (Eigen::Index j = 0; j < L.cols(); ++j) {
    design.channels[j].name = "channel " + std::to_string(j);
    DesignChannel(design, L_unit, static_cast<int>(j), options, &design.channels[j]);
  }
  return design;
}

}  // namespace fdi::geometric
