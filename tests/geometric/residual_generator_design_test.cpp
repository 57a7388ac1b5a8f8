#include "fdi/geometric/residual_generator_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "fdi/common/error.hpp"
#include "fdi/geometric/bank_analysis.hpp"
#include "fdi/geometric/monitor_bank.hpp"
#include "fdi/geometric/subspace.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using testing::Platoon;

ResidualDesignOptions Options(bool discrete, double pole = -2.0) {
  ResidualDesignOptions o;
  o.period_s = discrete ? 0.01 : 0.0;
  o.poles = {pole};
  return o;
}

double OutsideFraction(const Eigen::MatrixXd& V, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd P = X - V * (V.transpose() * X);
  return P.norm() / std::max(1e-300, X.norm());
}

// Samples (every h seconds, `samples` of them) of every residual of a continuous design when
// one fault along `d` starts at t = 0 as a unit step or a unit ramp. The plant, the filters and
// the fault generator form one LTI system, sampled exactly by its matrix exponential.
Eigen::MatrixXd SimulateContinuous(const ResidualBankDesign& design, const Eigen::VectorXd& d,
                                   bool ramp, double h, int samples) {
  const Eigen::Index n = design.states();
  Eigen::Index q = 0;
  for (const auto& ch : design.channels) q += ch.Q.rows();
  const Eigen::Index N = n + q + 2;
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(N, N);
  Ac.topLeftCorner(n, n) = design.plant.A;
  Ac.block(0, n + q, n, 1) = d;  // ẋ = A x + d f
  Ac(n + q, n + q + 1) = 1.0;    // ḟ = f_d
  Eigen::MatrixXd Cr = Eigen::MatrixXd::Zero(design.channels.size(), N);
  Eigen::Index o = n;
  for (size_t j = 0; j < design.channels.size(); ++j) {
    const ChannelDesign& ch = design.channels[j];
    const Eigen::Index qj = ch.Q.rows();
    Ac.block(o, o, qj, qj) = ch.F;  // ẇ = F w − Kz C x
    Ac.block(o, 0, qj, n) = -ch.Kz * design.plant.C;
    Cr.block(j, o, 1, qj) = ch.c * ch.M;  // r = c (M w − H C x)
    Cr.block(j, 0, 1, n) = -ch.c * ch.H * design.plant.C;
    o += qj;
  }
  const Eigen::MatrixXd step = (Ac * h).exp();
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(N);
  xi(n + q + (ramp ? 1 : 0)) = 1.0;
  Eigen::MatrixXd r(design.channels.size(), samples);
  for (int k = 0; k < samples; ++k) {
    r.col(k) = Cr * xi;
    xi = step * xi;
  }
  return r;
}

struct Case {
  int n;
  bool unequal;
  bool discrete;
};

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  return "n" + std::to_string(info.param.n) + (info.param.unequal ? "_unequal" : "_equal") +
         (info.param.discrete ? "_discrete" : "_continuous");
}

class FollowerBank : public ::testing::TestWithParam<Case> {};

// The promises of Theorem 1 and DESIGN §3.3–§4 for every channel of the follower bank.
TEST_P(FollowerBank, DecouplingTheory) {
  const Case c = GetParam();
  const model::MonitorModel m = Platoon(c.n, c.unequal);
  const ResidualBankDesign d = DesignMonitorBank(m, ChannelSet::kFollowers, Options(c.discrete));
  const Eigen::MatrixXd& A = d.state_matrix;
  const Eigen::MatrixXd& C = d.plant.C;
  ASSERT_EQ(static_cast<int>(d.channels.size()), c.n - 1);
  const Eigen::MatrixXd dirs = ChannelDirections(m, ChannelSet::kFollowers);
  const BankAnalysis a = AnalyzeBank(d, dirs);
  const BankAnalysis av = AnalyzeBank(d);  // over the vehicles e_0..e_{n−1}
  for (int j = 0; j < c.n - 1; ++j) {
    const ChannelDesign& ch = d.channels[j];
    ASSERT_EQ(ch.status, ChannelStatus::kOk) << ch.name << ": " << ch.reason;
    EXPECT_EQ(ch.W.dimension(), c.n - 2);
    EXPECT_EQ(ch.S.dimension(), c.n - 1);
    const Eigen::MatrixXd& S = ch.S.basis;
    // Friend: (A + D0 C) S* ⊆ S*.
    const Eigen::MatrixXd AS = (A + ch.D0 * C) * S;
    EXPECT_LT((AS - S * (S.transpose() * AS)).norm(), 1e-9 * std::max(1.0, A.norm()));
    // S* contains every decoupled fault direction and not the channel's own.
    for (int i = 0; i < c.n - 1; ++i) {
      const double out = OutsideFraction(S, d.fault_matrix.col(i));
      if (i != j) {
        EXPECT_LT(out, 1e-10) << "channel " << j << " direction " << i;
      } else {
        EXPECT_GT(out, 1e-3);
      }
    }
    // Q S* = 0, H C S* = 0, orthonormal rows.
    EXPECT_LT((ch.Q * S).norm(), 1e-12);
    EXPECT_LT((ch.H * C * S).norm(), 1e-9);
    EXPECT_TRUE(IsOrthonormal(ch.Q.transpose()));
    // Placed pole where asked, verified independently.
    const double want = c.discrete ? std::exp(-2.0 * 0.01) : -2.0;
    Eigen::EigenSolver<Eigen::MatrixXd> eig(ch.F, false);
    for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
      EXPECT_NEAR(std::abs(eig.eigenvalues()(k) - want), 0.0, 1e-9);
    }
    // Decoupled Markov parameters relative to the diagonal.
    const double own = a.markov[j].col(j).cwiseAbs().maxCoeff();
    EXPECT_GT(own, 0.0);
    for (int i = 0; i < c.n - 1; ++i) {
      if (i == j) continue;
      EXPECT_LE(a.markov[j].col(i).cwiseAbs().maxCoeff(), 1e-9 * own)
          << "r" << j + 1 << " to follower " << i + 1;
      EXPECT_LE(std::abs(a.dc_gain(j, i)), 1e-9);
    }
    // DC normalisation r_j ≈ f_j; the leader's fault shows with gain −1 (DESIGN §3.3).
    EXPECT_NEAR(a.dc_gain(j, j), 1.0, 1e-9);
    EXPECT_NEAR(av.dc_gain(j, 0), -1.0, 1e-8);
  }
}

// Exact samples of the continuous design's step and ramp responses: off-diagonal ≤ 1e-9 of the
// diagonal. (The discrete design is simulated in residual_generator_test.)
class ContinuousFollowerBank : public ::testing::TestWithParam<Case> {};

TEST_P(ContinuousFollowerBank, StepAndRampResponsesAreDecoupled) {
  const Case c = GetParam();
  const model::MonitorModel m = Platoon(c.n, c.unequal);
  const ResidualBankDesign d = DesignMonitorBank(m, ChannelSet::kFollowers, Options(false));
  for (bool ramp : {false, true}) {
    std::vector<Eigen::MatrixXd> responses;
    for (int i = 0; i < c.n - 1; ++i) {
      responses.push_back(SimulateContinuous(d, d.L.col(i), ramp, 0.05, 120));
    }
    for (int i = 0; i < c.n - 1; ++i) {
      const double diag = responses[i].row(i).cwiseAbs().maxCoeff();
      EXPECT_GT(diag, 0.5);
      for (int j = 0; j < c.n - 1; ++j) {
        if (j == i) continue;
        EXPECT_LE(responses[i].row(j).cwiseAbs().maxCoeff(), 1e-9 * diag)
            << (ramp ? "ramp" : "step") << " of follower " << i + 1 << " in r" << j + 1;
      }
    }
    // Steady state of a step: r_i → 1.
    if (!ramp) {
      EXPECT_NEAR(responses[0](0, responses[0].cols() - 1), 1.0, 1e-4);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Platoons, FollowerBank,
                         ::testing::Values(Case{3, false, false}, Case{3, false, true},
                                           Case{3, true, false}, Case{3, true, true},
                                           Case{6, false, false}, Case{6, false, true},
                                           Case{6, true, false}, Case{6, true, true},
                                           Case{20, false, false}, Case{20, false, true},
                                           Case{20, true, false}, Case{20, true, true}),
                         Name);
INSTANTIATE_TEST_SUITE_P(Platoons, ContinuousFollowerBank,
                         ::testing::Values(Case{3, false, false}, Case{3, true, false},
                                           Case{6, false, false}, Case{6, true, false},
                                           Case{20, false, false}, Case{20, true, false}),
                         Name);

// The same design in rotated coordinates x = T x': the subspaces map by T (principal angles),
// poles and fault-to-residual gains do not change.
TEST(ResidualGeneratorDesign, UnchangedUnderAnOrthogonalChangeOfCoordinates) {
  std::mt19937 rng(17);
  for (bool discrete : {false, true}) {
    const model::MonitorModel m = Platoon(6, true);
    const LinearPlant plant = MonitorPlant(m);
    const Eigen::MatrixXd L = ChannelDirections(m, ChannelSet::kFollowers);
    const Eigen::MatrixXd T = testing::RandomOrthogonal(6, rng);
    const LinearPlant rotated{T.transpose() * plant.A * T, T.transpose() * plant.B, plant.C * T,
                              plant.c_z};
    const ResidualBankDesign d = DesignResidualBank(plant, L, Options(discrete));
    const ResidualBankDesign dr = DesignResidualBank(rotated, T.transpose() * L, Options(discrete));
    const BankAnalysis a = AnalyzeBank(d);
    const BankAnalysis ar = AnalyzeBank(dr, T.transpose());  // e_i in the new coordinates
    for (size_t j = 0; j < d.channels.size(); ++j) {
      const ChannelDesign& x = d.channels[j];
      const ChannelDesign& y = dr.channels[j];
      ASSERT_TRUE(x.feasible() && y.feasible());
      EXPECT_LT(SubspaceDistance(T * y.W.basis, x.W.basis), 1e-9);
      EXPECT_LT(SubspaceDistance(T * y.S.basis, x.S.basis), 1e-9);
      EXPECT_NEAR(y.F(0, 0), x.F(0, 0), 1e-12);
    }
    EXPECT_LT((a.dc_gain - ar.dc_gain).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// A generic system that is not a platoon: n = 7, p = 3, two fault channels. S* = W* is 1-D,
// the quotient has 6 states and 2 outputs, so the multi-output pole placement is exercised.
TEST(ResidualGeneratorDesign, GenericMultiOutputSystems) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    LinearPlant plant{testing::RandomMatrix(7, 7, rng), testing::RandomMatrix(7, 2, rng),
                      testing::RandomMatrix(3, 7, rng), Eigen::VectorXd()};
    const Eigen::MatrixXd L = testing::RandomMatrix(7, 2, rng);
    for (bool discrete : {false, true}) {
      ResidualDesignOptions o = Options(discrete);
      o.poles = {-1.0, -1.5, -2.0, -2.5, -3.0, -3.5};
      const ResidualBankDesign d = DesignResidualBank(plant, L, o);
      const BankAnalysis a = AnalyzeBank(d, L);
      for (int j = 0; j < 2; ++j) {
        const ChannelDesign& ch = d.channels[j];
        ASSERT_EQ(ch.status, ChannelStatus::kOk) << "seed " << seed << ": " << ch.reason;
        ASSERT_EQ(ch.quotient_dimension(), 6);
        EXPECT_EQ(ch.H.rows(), 2);
        EXPECT_LT(ch.friend_residual, 1e-9);
        EXPECT_LT(ch.placement.max_pole_error, 1e-8);
        Eigen::EigenSolver<Eigen::MatrixXd> eig(ch.F, false);
        for (auto p : o.poles) {
          const std::complex<double> want = discrete ? std::exp(p * 0.01) : p;
          double best = 1e300;
          for (Eigen::Index k = 0; k < 6; ++k) {
            best = std::min(best, std::abs(eig.eigenvalues()(k) - want));
          }
          EXPECT_LT(best, 1e-7) << want;
        }
        const int other = 1 - j;
        EXPECT_LE(a.markov[j].col(other).cwiseAbs().maxCoeff(),
                  1e-9 * a.markov[j].col(j).cwiseAbs().maxCoeff());
        EXPECT_NEAR(a.dc_gain(j, j), 1.0, 1e-8);
      }
    }
  }
}

// DESIGN §4: any tolerance in [1e-13, 1e-2] gives the same subspaces.
TEST(ResidualGeneratorDesign, ToleranceRangeGivesTheSameBank) {
  const model::MonitorModel m = Platoon(6, true);
  const BankAnalysis ref = AnalyzeBank(DesignMonitorBank(m));
  for (double tol : {1e-13, 1e-6, 1e-2}) {
    ResidualDesignOptions o;
    o.subspace.rank.tolerance = tol;
    const ResidualBankDesign d = DesignMonitorBank(m, ChannelSet::kFollowers, o);
    for (const auto& ch : d.channels) {
      ASSERT_EQ(ch.status, ChannelStatus::kOk) << tol;
      EXPECT_EQ(ch.S.dimension(), 5);
    }
    EXPECT_LT((AnalyzeBank(d).dc_gain - ref.dc_gain).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(ResidualGeneratorDesign, AllVehicleChannelsAreNotIsolable) {
  for (int n : {3, 6}) {
    for (bool discrete : {false, true}) {
      const ResidualBankDesign d =
          DesignMonitorBank(Platoon(n, true), ChannelSet::kAllVehicles, Options(discrete));
      ASSERT_EQ(static_cast<int>(d.channels.size()), n);
      EXPECT_EQ(d.feasible_channels(), 0);
      for (const auto& ch : d.channels) {
        EXPECT_EQ(ch.status, ChannelStatus::kNotIsolable);
        EXPECT_EQ(ch.S.dimension(), n);
        EXPECT_NE(ch.reason.find("Theorem 1 fails"), std::string::npos) << ch.reason;
      }
    }
  }
}

TEST(ResidualGeneratorDesign, PaperModelLastResidualHasZeroDcGain) {
  for (int n : {3, 5}) {
    const ResidualBankDesign d = DesignMonitorBank(
        Platoon(n, false, 7, model::ModelVariant::kPaper), ChannelSet::kFollowers, Options(true));
    for (int j = 0; j < n - 2; ++j) EXPECT_EQ(d.channels[j].status, ChannelStatus::kOk);
    const ChannelDesign& last = d.channels.back();
    EXPECT_EQ(last.status, ChannelStatus::kZeroDcGain);
    EXPECT_TRUE(last.feasible());
    EXPECT_NE(last.reason.find("zero DC gain"), std::string::npos) << last.reason;
    const BankAnalysis a = AnalyzeBank(d);
    EXPECT_LT(std::abs(a.dc_gain(n - 2, n - 1)), 1e-9);
    EXPECT_EQ(a.signature(n - 2, n - 1), 1);  // seen, but only transiently
    // The corrected model does not have the defect.
    const BankAnalysis ac = AnalyzeBank(DesignMonitorBank(Platoon(n, false)));
    EXPECT_NEAR(ac.dc_gain(n - 2, n - 1), 1.0, 1e-9);
  }
}

TEST(ResidualGeneratorDesign, SpacingChannelsAreDecoupledToo) {
  for (int n : {3, 6}) {
    const model::MonitorModel m = Platoon(n, true);
    const ResidualBankDesign d = DesignMonitorBank(m, ChannelSet::kSpacings);
    const BankAnalysis a = AnalyzeBank(d, m.G);
    for (int j = 0; j < n - 1; ++j) {
      ASSERT_EQ(d.channels[j].status, ChannelStatus::kOk) << d.channels[j].reason;
      EXPECT_NEAR(a.dc_gain(j, j), 1.0, 1e-9);
      for (int i = 0; i < n - 1; ++i) {
        if (i != j) {
          EXPECT_EQ(a.signature(j, i), 0) << j << "," << i;
        }
      }
    }
  }
}

TEST(ResidualGeneratorDesign, WrongNumberOfPolesIsReportedPerChannel) {
  ResidualDesignOptions o;
  o.poles = {-1.0, -2.0};  // the follower quotient is 1-D
  const ResidualBankDesign d = DesignMonitorBank(Platoon(3, false), ChannelSet::kFollowers, o);
  EXPECT_EQ(d.channels[0].status, ChannelStatus::kPolePlacementFailed);
  EXPECT_NE(d.channels[0].reason.find("2 poles were given"), std::string::npos);
}

TEST(ResidualGeneratorDesign, BadInputThrowsWithAMessage) {
  const model::MonitorModel m = Platoon(3, false);
  Eigen::MatrixXd L = ChannelDirections(m, ChannelSet::kFollowers);
  L.col(1).setZero();
  try {
    DesignResidualBank(MonitorPlant(m), L, Options(true));
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("column 1 of L is zero"), std::string::npos) << e.what();
  }
  try {
    DesignMonitorBank(m, ChannelSet::kFollowers, Options(true, 0.5));
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("negative real part"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DesignResidualBank(MonitorPlant(m), Eigen::MatrixXd::Identity(2, 2)),
               InvalidArgument);
  ResidualDesignOptions o;
  o.period_s = -1.0;
  EXPECT_THROW(DesignMonitorBank(m, ChannelSet::kFollowers, o), InvalidArgument);
}

// DESIGN §4 reference values: n = 3, k = 1, T = 0.01 s, λ = −2 s⁻¹, channel 1 (vehicle 1).
TEST(ResidualGeneratorDesign, MatchesDesignReferenceValuesForThreeVehicles) {
  const ResidualBankDesign d = DesignMonitorBank(Platoon(3, false), ChannelSet::kFollowers);
  ASSERT_EQ(d.channels.size(), 2u);
  const ChannelDesign& ch = d.channels[0];
  ASSERT_EQ(ch.status, ChannelStatus::kOk) << ch.reason;
  EXPECT_EQ(ch.name, "r1");
  ASSERT_EQ(ch.Q.rows(), 1);
  // Q and H are defined up to sign; M and c follow the signs of Q and H.
  const double sq = ch.Q(0, 1) > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(sq * ch.Q(0, 0), -0.70534, 1e-5);
  EXPECT_NEAR(sq * ch.Q(0, 1), 0.70886, 1e-5);
  EXPECT_NEAR(sq * ch.Q(0, 2), -0.00351, 1e-5);
  ASSERT_EQ(ch.H.rows(), 1);
  const double sh = ch.H(0, 0) < 0 ? 1.0 : -1.0;
  EXPECT_NEAR(sh * ch.H(0, 0), -0.99999, 1e-5);
  EXPECT_NEAR(sh * ch.H(0, 1), 0.00498, 1e-5);
  EXPECT_NEAR(sq * sh * ch.M(0, 0), 1.41773, 1e-5);
  EXPECT_NEAR(ch.F(0, 0), 0.980199, 1e-6);
  EXPECT_NEAR(sh * ch.c(0), -2.00004, 1e-5);
  const BankAnalysis a = AnalyzeBank(d);
  EXPECT_NEAR(a.dc_gain(0, 0), -1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(0, 1), 1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(0, 2), 0.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 0), -1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 2), 1.0, 1e-9);
}

}  // namespace
}  // namespace fdi::geometric
