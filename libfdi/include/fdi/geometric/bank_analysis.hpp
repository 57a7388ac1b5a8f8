#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "fdi/geometric/residual_generator_design.hpp"

namespace fdi::geometric {

/// Options of AnalyzeBank.
///
/// Default: structural_tolerance = 1e-8.
struct BankAnalysisOptions {
  /// Residual j counts as responding to fault direction d when some Markov parameter exceeds
  /// structural_tolerance · (the largest Markov parameter of r_j to its own channel).
  double structural_tolerance = 1e-8;
};

/// What a single fault can be told apart from (Definition 1).
enum class FaultIsolability {
  kIsolable,        ///< Its residual set Ω_i is nonempty and no other fault has the same one.
  kDetectableOnly,  ///< Ω_i is nonempty but shared with another fault.
  kInvisible,       ///< No residual responds.
};

/// "isolable", "detectable_only", "invisible".
const char* ToString(FaultIsolability isolability);

/// Fault-to-residual behaviour of a bank over a set of fault directions d_0..d_{k−1}
/// (the vehicle directions e_0..e_{n−1} by default).
struct BankAnalysis {
  /// channels×k DC gains from a unit constant fault along d_i to r_j; NaN rows for infeasible
  /// channels. Discrete: −c M (I − F)⁻¹ QΨ d_i; continuous: c M F⁻¹ Q d_i.
  Eigen::MatrixXd dc_gain;
  /// Per channel, q×k Markov parameters h_l = −c M F^l QΨ d_i (l = 0..q−1; continuous: Q d_i):
  /// the transfer d_i → r_j is zero iff they all vanish (Cayley–Hamilton). Empty if infeasible.
  std::vector<Eigen::MatrixXd> markov;
  /// channels×k: 1 if r_j responds to d_i, 0 if it is structurally blind, −1 if infeasible.
  Eigen::MatrixXi signature;
  /// Ω_i: indices of the residuals that respond to fault i (Definition 1).
  std::vector<std::vector<int>> omega;
  std::vector<FaultIsolability> isolability;  ///< One per fault direction.

  /// One line per fault: "fault i: isolable (Ω = {1, 2})".
  std::string Summary() const;
};

/// Analyses `design` over the fault directions `directions` (n×k, in the plant's coordinates;
/// mapped through Ψ for a discrete design).
/// @throws fdi::InvalidArgument if `directions` does not have n rows or options are invalid.
BankAnalysis AnalyzeBank(const ResidualBankDesign& design, const Eigen::MatrixXd& directions,
                         const BankAnalysisOptions& options = {});

/// AnalyzeBank over e_0..e_{n−1}.
BankAnalysis AnalyzeBank(const ResidualBankDesign& design, const BankAnalysisOptions& options = {});

}  // namespace fdi::geometric
