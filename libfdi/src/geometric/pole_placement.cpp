#include "fdi/geometric/pole_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "fdi/common/error.hpp"
#include "internal.hpp"

namespace fdi::geometric {
namespace {

using Complex = std::complex<double>;

bool Close(Complex a, Complex b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

// One diagonal unit of Λ: a real pole (size 1) or a pair a ± ib, b > 0 (size 2).
struct Unit {
  double re = 0.0, im = 0.0;
  int size = 1;
};

void ValidatePoles(const std::vector<Complex>& poles, Eigen::Index n) {
  if (static_cast<Eigen::Index>(poles.size()) != n) {
    throw InvalidArgument("pole placement: " + std::to_string(n) + " poles are needed, got " +
                          std::to_string(poles.size()));
  }
  for (const Complex& p : poles) {
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw InvalidArgument("pole placement: the poles must be finite");
    }
  }
  // Closed under conjugation: every pole with a nonzero imaginary part is matched by its
  // conjugate, counted with multiplicity.
  std::vector<bool> used(poles.size(), false);
  for (size_t i = 0; i < poles.size(); ++i) {
    if (used[i] || poles[i].imag() == 0.0) continue;
    used[i] = true;
    bool found = false;
    for (size_t j = 0; j < poles.size() && !found; ++j) {
      if (!used[j] && Close(poles[j], std::conj(poles[i]))) {
        used[j] = true;
        found = true;
      }
    }
    if (!found) {
      std::ostringstream os;
      os << "pole placement: the poles must be closed under conjugation (" << poles[i]
         << " has no conjugate)";
      throw InvalidArgument(os.str());
    }
  }
}

// Λ: real block upper-triangular with the asked spectrum. Equal units are chained with an
// identity coupling into at most `inputs` chains (a single-input pair cannot reach a derogatory
// matrix). Returns the longest chain.
int BuildLambda(const std::vector<Complex>& poles, int inputs, Eigen::MatrixXd* lambda,
                std::vector<std::pair<int, int>>* units_out) {
  std::vector<Unit> units;
  for (const Complex& p : poles) {
    if (p.imag() == 0.0) {
      units.push_back({p.real(), 0.0, 1});
    } else if (p.imag() > 0.0) {
      units.push_back({p.real(), p.imag(), 2});
    }
  }
  std::sort(units.begin(), units.end(),
            [](const Unit& a, const Unit& b) { return a.re != b.re ? a.re < b.re : a.im < b.im; });
  const int n = static_cast<int>(poles.size());
  lambda->setZero(n, n);
  units_out->clear();
  int offset = 0, longest = 1;
  for (size_t g = 0; g < units.size();) {
    size_t h = g;
    while (h < units.size() && Close({units[h].re, units[h].im}, {units[g].re, units[g].im})) ++h;
    const int k = static_cast<int>(h - g);
    const int chains = std::max(1, std::min(k, inputs));
    for (int c = 0; c < chains; ++c) {
      const int length = k / chains + (c < k % chains ? 1 : 0);
      longest = std::max(longest, length);
      for (int u = 0; u < length; ++u) {
        const Unit& unit = units[g];
        const int s = unit.size;
        if (s == 1) {
          (*lambda)(offset, offset) = unit.re;
        } else {
          lambda->block(offset, offset, 2, 2) << unit.re, unit.im, -unit.im, unit.re;
        }
        if (u > 0) lambda->block(offset - s, offset, s, s).setIdentity();  // Jordan coupling
        units_out->push_back({offset, s});
        offset += s;
      }
    }
    g = h;
  }
  return longest;
}

// Solves A X − X Λ = R for Λ block upper-triangular, one unit of columns at a time. Returns the
// smallest reciprocal condition number of the unit systems (0 when A and Λ share a pole).
double SolveSylvester(const Eigen::MatrixXd& A, const Eigen::MatrixXd& lambda,
                      const std::vector<std::pair<int, int>>& units, const Eigen::MatrixXd& R,
                      Eigen::MatrixXd* X) {
  const Eigen::Index n = A.rows();
  X->setZero(n, lambda.cols());
  double rcond = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (const auto& [o, s] : units) {
    Eigen::MatrixXd rhs = R.middleCols(o, s);
    if (o > 0) rhs += X->leftCols(o) * lambda.block(0, o, o, s);
    if (s == 1) {
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(A - lambda(o, o) * I);
      rcond = std::min(rcond, lu.rcond());
      X->col(o) = lu.solve(rhs);
    } else {
      const double a = lambda(o, o), b = lambda(o, o + 1);
      // [x1 x2] [[a, b], [−b, a]] = [a x1 − b x2, b x1 + a x2].
      Eigen::MatrixXd big(2 * n, 2 * n);
      big << A - a * I, b * I, -b * I, A - a * I;
      Eigen::VectorXd r(2 * n);
      r << rhs.col(0), rhs.col(1);
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(big);
      rcond = std::min(rcond, lu.rcond());
      const Eigen::VectorXd x = lu.solve(r);
      X->col(o) = x.head(n);
      X->col(o + 1) = x.tail(n);
    }
  }
  return rcond;
}

double Condition(const Eigen::MatrixXd& X) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s.size() == 0) return 1.0;
  if (s(s.size() - 1) == 0.0) return std::numeric_limits<double>::infinity();
  return s(0) / s(s.size() - 1);
}

// Greedy nearest matching of asked to achieved poles; max relative error.
double MatchPoles(const std::vector<Complex>& asked, const std::vector<Complex>& achieved) {
  std::vector<bool> used(achieved.size(), false);
  double worst = 0.0;
  for (const Complex& p : asked) {
    double best = std::numeric_limits<double>::infinity();
    size_t best_j = 0;
    for (size_t j = 0; j < achieved.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(achieved[j] - p);
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    if (!achieved.empty()) used[best_j] = true;
    worst = std::max(worst, best / std::max(1.0, std::abs(p)));
  }
  return worst;
}

}  // namespace

PolePlacementResult PlaceStateFeedbackPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                            const std::vector<Complex>& poles,
                                            const PolePlacementOptions& options) {
  if (A.rows() != A.cols()) throw InvalidArgument("pole placement: A must be square");
  internal::RequireRows(B, A.rows(), "pole placement (B)");
  internal::RequireFinite(A, "pole placement (A)");
  internal::RequireFinite(B, "pole placement (B)");
  options.rank.Validate();
  if (options.attempts < 1) throw InvalidArgument("pole placement: attempts must be ≥ 1");
  if (!(options.tolerance > 0.0 && options.tolerance < 1.0)) {
    throw InvalidArgument("pole placement: tolerance must be in (0, 1)");
  }
  if (!(options.max_condition > 1.0)) {
    throw InvalidArgument("pole placement: max_condition must be > 1");
  }
  const Eigen::Index n = A.rows(), m = B.cols();
  ValidatePoles(poles, n);

  PolePlacementResult result;
  result.gain = Eigen::MatrixXd::Zero(m, n);
  if (n == 0) {
    result.status = PolePlacementStatus::kOk;
    result.eigenvector_condition = 1.0;
    result.message = "nothing to place";
    return result;
  }

  // Controllable subspace: the smallest A-invariant subspace containing Im B.
  RankDecision d;
  Eigen::MatrixXd R = Orth(B, options.rank, &d);
  const int rank_b = static_cast<int>(R.cols());
  for (Eigen::Index k = 0; k < n && R.cols() < n; ++k) {
    Eigen::MatrixXd next = Sum(R, A * R, options.rank);
    if (next.cols() == R.cols()) break;
    R = std::move(next);
  }
  result.controllable_dimension = static_cast<int>(R.cols());
  if (R.cols() < n) {
    result.status = PolePlacementStatus::kUncontrollable;
    result.message = "the pair is not controllable: the controllable subspace has dimension " +
                     std::to_string(R.cols()) + " of " + std::to_string(n);
    return result;
  }

  Eigen::MatrixXd lambda;
  std::vector<std::pair<int, int>> units;
  const int longest = BuildLambda(poles, rank_b, &lambda, &units);

  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double a_scale = std::max(1.0, A.norm()) / std::max(1e-300, B.norm());
  double best_cond = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd X, G, K1;
  for (int attempt = 0; attempt < options.attempts; ++attempt) {
    G = Eigen::MatrixXd::NullaryExpr(m, n, [&]() { return normal(rng); });
    // Attempts after the first also shift A by a random feedback K1, which moves an open-loop
    // eigenvalue that coincides with an asked pole (the Sylvester equation is then singular).
    K1 = Eigen::MatrixXd::Zero(m, n);
    if (attempt % 2 == 1)
      K1 = a_scale * Eigen::MatrixXd::NullaryExpr(m, n, [&]() { return normal(rng); });
    const Eigen::MatrixXd As = A + B * K1;
    const double rcond = SolveSylvester(As, lambda, units, -B * G, &X);
    if (!(rcond > 1.0 / options.max_condition)) continue;
    const double cond = Condition(X);
    if (!(cond < options.max_condition) || cond >= best_cond) continue;
    best_cond = cond;
    // K = K1 + G X⁻¹, i.e. Xᵀ (K − K1)ᵀ = Gᵀ.
    result.gain = K1 + X.transpose().partialPivLu().solve(G.transpose()).transpose();
  }
  if (!std::isfinite(best_cond)) {
    result.status = PolePlacementStatus::kInaccurate;
    result.message = "no attempt gave a well-conditioned eigenvector basis";
    return result;
  }
  result.eigenvector_condition = best_cond;
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A + B * result.gain, false);
  result.achieved.assign(eig.eigenvalues().data(), eig.eigenvalues().data() + n);
  result.max_pole_error = MatchPoles(poles, result.achieved);
  const double accepted = std::pow(options.tolerance, 1.0 / longest);
  std::ostringstream os;
  os << "max relative pole error " << result.max_pole_error << " (accepted " << accepted
     << "), eigenvector condition " << best_cond;
  result.message = os.str();
  result.status = result.max_pole_error <= accepted ? PolePlacementStatus::kOk
                                                    : PolePlacementStatus::kInaccurate;
  return result;
}

PolePlacementResult PlaceObserverPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                       const std::vector<Complex>& poles,
                                       const PolePlacementOptions& options) {
  if (C.cols() != A.rows()) {
    throw InvalidArgument("pole placement: C must have as many columns as A has rows");
  }
  PolePlacementResult r = PlaceStateFeedbackPoles(A.transpose(), C.transpose(), poles, options);
  r.gain.transposeInPlace();
  if (r.status == PolePlacementStatus::kUncontrollable) {
    r.message = "the pair (C, A) is not observable: the observable subspace has dimension " +
                std::to_string(r.controllable_dimension) + " of " + std::to_string(A.rows());
  }
  return r;
}

}  // namespace fdi::geometric
