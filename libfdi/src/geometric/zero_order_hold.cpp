#include "fdi/geometric/zero_order_hold.hpp"

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "fdi/common/error.hpp"
#include "internal.hpp"

namespace fdi::geometric {

ZeroOrderHold DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, double period_s) {
  if (A.rows() != A.cols()) throw InvalidArgument("DiscretizeZeroOrderHold: A must be square");
  internal::RequireFinite(A, "DiscretizeZeroOrderHold");
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw InvalidArgument("DiscretizeZeroOrderHold: the period must be positive and finite (got " +
                          std::to_string(period_s) + ")");
  }
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  aug.topLeftCorner(n, n) = A * period_s;
  aug.topRightCorner(n, n).setIdentity();
  aug.topRightCorner(n, n) *= period_s;
  const Eigen::MatrixXd e = aug.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, n)};
}

}  // namespace fdi::geometric
