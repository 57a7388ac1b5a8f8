#include "fdi/geometric/subspace.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fdi/common/error.hpp"
#include "internal.hpp"

namespace fdi::geometric {
namespace internal {

RankDecision DecideRank(const Eigen::VectorXd& singular_values, double scale, double tolerance) {
  RankDecision d;
  const double sigma1 = singular_values.size() > 0 ? singular_values(0) : 0.0;
  d.scale = std::max({1.0, sigma1, scale});
  d.threshold = tolerance * d.scale;
  int r = 0;
  while (r < singular_values.size() && singular_values(r) > d.threshold) ++r;
  d.rank = r;
  if (r > 0) d.smallest_kept = singular_values(r - 1);
  if (r < singular_values.size()) d.largest_dropped = singular_values(r);
  return d;
}

void RequireFinite(const Eigen::MatrixXd& X, const char* what) {
  if (!X.allFinite()) {
    throw InvalidArgument(std::string(what) + ": the matrix has a non-finite entry");
  }
}

void RequireRows(const Eigen::MatrixXd& X, Eigen::Index rows, const char* what) {
  if (X.rows() != rows) {
    throw InvalidArgument(std::string(what) + ": expected " + std::to_string(rows) + " rows, got " +
                          std::to_string(X.rows()));
  }
}

void Store(const RankDecision& d, RankDecision* out) {
  if (out != nullptr) *out = d;
}

}  // namespace internal

namespace {

using internal::DecideRank;

// Y with its component in Im V removed, twice (classical Gram–Schmidt needs the second pass
// to be orthogonal to working precision).
Eigen::MatrixXd ProjectOut(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Y) {
  if (V.cols() == 0) return Y;
  Eigen::MatrixXd P = Y - V * (V.transpose() * Y);
  P -= V * (V.transpose() * P);
  return P;
}

}  // namespace

void RankOptions::Validate() const {
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    throw InvalidArgument("RankOptions.tolerance must be in (0, 1) (got " +
                          std::to_string(tolerance) + ")");
  }
}

double RankDecision::Gap() const {
  if (largest_dropped == 0.0) return std::numeric_limits<double>::infinity();
  if (rank == 0) return scale / largest_dropped;
  return smallest_kept / largest_dropped;
}

Eigen::MatrixXd Orth(const Eigen::MatrixXd& X, const RankOptions& options, RankDecision* decision) {
  options.Validate();
  internal::RequireFinite(X, "Orth");
  if (X.cols() == 0 || X.rows() == 0) {
    internal::Store(RankDecision{}, decision);
    return Eigen::MatrixXd(X.rows(), 0);
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinU);
  const RankDecision d = DecideRank(svd.singularValues(), 0.0, options.tolerance);
  internal::Store(d, decision);
  return svd.matrixU().leftCols(d.rank);
}

Eigen::MatrixXd Null(const Eigen::MatrixXd& X, const RankOptions& options, RankDecision* decision) {
  options.Validate();
  internal::RequireFinite(X, "Null");
  const Eigen::Index n = X.cols();
  if (X.rows() == 0 || n == 0) {
    internal::Store(RankDecision{}, decision);
    return Eigen::MatrixXd::Identity(n, n);
  }
  if (X.rows() < n) {
    // Wide X: Ker X = (Im Xᵀ)⊥, from a thin SVD of Xᵀ (n×m) and a Householder complement.
    Eigen::BDCSVD<Eigen::MatrixXd> svd(X.transpose(), Eigen::ComputeThinU);
    const RankDecision d = DecideRank(svd.singularValues(), 0.0, options.tolerance);
    internal::Store(d, decision);
    return Complement(svd.matrixU().leftCols(d.rank));
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinV);
  const RankDecision d = DecideRank(svd.singularValues(), 0.0, options.tolerance);
  internal::Store(d, decision);
  return svd.matrixV().rightCols(n - d.rank);
}

Eigen::MatrixXd Complement(const Eigen::MatrixXd& V) {
  const Eigen::Index n = V.rows(), k = V.cols();
  if (k == 0) return Eigen::MatrixXd::Identity(n, n);
  if (k > n) throw InvalidArgument("Complement: V has more columns than rows");
  // V spans the whole space: nothing is left. (E below would be n×0, without storage, and its
  // bottomRows(0) a block at row n of no data: undefined behaviour, found by run_csv_fuzzer.)
  if (k == n) return Eigen::MatrixXd(n, 0);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n - k);
  E.bottomRows(n - k).setIdentity();
  E.applyOnTheLeft(qr.householderQ());
  return E;
}

Eigen::MatrixXd Sum(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Y, const RankOptions& options,
                    RankDecision* decision) {
  options.Validate();
  internal::RequireRows(Y, V.rows(), "Sum");
  internal::RequireFinite(Y, "Sum");
  if (Y.cols() == 0) {
    internal::Store(RankDecision{}, decision);
    return V;
  }
  const Eigen::MatrixXd P = ProjectOut(V, Y);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeThinU);
  // Scale: max(1, ‖Y‖_F) bounds σ_1([V, Y]) within √rank(Y), so a rounding-level remainder of
  // a large Y is dropped.
  const RankDecision d = DecideRank(svd.singularValues(), Y.norm(), options.tolerance);
  internal::Store(d, decision);
  Eigen::MatrixXd out(V.rows(), V.cols() + d.rank);
  out << V, svd.matrixU().leftCols(d.rank);
  return out;
}

Eigen::MatrixXd Intersection(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W,
                             const RankOptions& options, RankDecision* decision) {
  options.Validate();
  internal::RequireRows(W, V.rows(), "Intersection");
  if (V.cols() == 0 || W.cols() == 0) {
    internal::Store(RankDecision{}, decision);
    return Eigen::MatrixXd(V.rows(), 0);
  }
  const Eigen::MatrixXd& big = V.cols() >= W.cols() ? V : W;
  const Eigen::MatrixXd& small = V.cols() >= W.cols() ? W : V;
  // x = small·a lies in Im big iff (I − big bigᵀ) small a = 0; the singular values of that
  // matrix are the sines of the principal angles (≤ 1, so the scale is 1).
  const Eigen::MatrixXd P = ProjectOut(big, small);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeFullV);
  const RankDecision d = DecideRank(svd.singularValues(), 0.0, options.tolerance);
  internal::Store(d, decision);
  // Singular values beyond min(n, l) are structurally zero; ComputeFullV covers them.
  return small * svd.matrixV().rightCols(small.cols() - d.rank);
}

Eigen::MatrixXd Preimage(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Z,
                         const RankOptions& options, RankDecision* decision) {
  options.Validate();
  if (A.rows() != A.cols()) throw InvalidArgument("Preimage: A must be square");
  internal::RequireRows(Z, A.rows(), "Preimage");
  internal::RequireFinite(A, "Preimage");
  const Eigen::MatrixXd N = Complement(Z);
  if (N.cols() == 0) {
    internal::Store(RankDecision{}, decision);
    return Eigen::MatrixXd::Identity(A.rows(), A.rows());
  }
  return Null(N.transpose() * A, options, decision);
}

Eigen::VectorXd PrincipalAngles(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W) {
  internal::RequireRows(W, V.rows(), "PrincipalAngles");
  const Eigen::MatrixXd& big = V.cols() >= W.cols() ? V : W;
  const Eigen::MatrixXd& small = V.cols() >= W.cols() ? W : V;
  const Eigen::Index l = small.cols();
  if (l == 0) return Eigen::VectorXd(0);
  Eigen::JacobiSVD<Eigen::MatrixXd> cos_svd(big.transpose() * small);
  Eigen::JacobiSVD<Eigen::MatrixXd> sin_svd(ProjectOut(big, small));
  const Eigen::VectorXd& c = cos_svd.singularValues();  // descending cosines
  const Eigen::VectorXd& s = sin_svd.singularValues();  // descending sines
  Eigen::VectorXd theta(l);
  for (Eigen::Index i = 0; i < l; ++i) {
    const double cosine = i < c.size() ? std::min(1.0, c(i)) : 0.0;
    const double sine = std::min(1.0, s(l - 1 - i));
    // asin is accurate for small angles, acos for angles near π/2.
    theta(i) = sine < std::sqrt(0.5) ? std::asin(sine) : std::acos(cosine);
  }
  return theta;
}

double SubspaceDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W) {
  if (V.cols() != W.cols()) return 1.0;
  if (V.cols() == 0) return 0.0;
  return std::sin(PrincipalAngles(V, W).maxCoeff());
}

bool IsOrthonormal(const Eigen::MatrixXd& V, double tolerance) {
  if (V.cols() == 0) return true;
  const Eigen::MatrixXd E = V.transpose() * V - Eigen::MatrixXd::Identity(V.cols(), V.cols());
  return E.cwiseAbs().maxCoeff() <= tolerance;
}

}  // namespace fdi::geometric
