// The run-time filters (ResidualBank, ResidualGenerator) driven by a simulated discrete plant.
#include "fdi/geometric/residual_generator.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "fdi/common/error.hpp"
#include "fdi/geometric/monitor_bank.hpp"
#include "test_support.hpp"

// AddressSanitizer owns malloc (deploy/test_sanitized.sh): there the count below is not taken.
#if defined(__SANITIZE_ADDRESS__)
#define FDI_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FDI_TEST_UNDER_ASAN 1
#endif
#endif

// Counts calls to malloc while g_counting is set (glibc: the executable's malloc interposes the
// library's). Eigen allocates through malloc, operator new does too.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
#ifdef FDI_TEST_UNDER_ASAN
constexpr bool kCountsMallocs = false;
#else
constexpr bool kCountsMallocs = true;
#endif
}  // namespace
#ifndef FDI_TEST_UNDER_ASAN
extern "C" void* __libc_malloc(size_t size);
extern "C" void* malloc(size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
#endif

namespace fdi::geometric {
namespace {

using testing::Platoon;

// The platoon monitor model, discretised exactly for inputs held over T (the same plant the
// discrete design assumes), with raw spacings z = C P + c_z.
class DiscretePlatoon {
 public:
  DiscretePlatoon(const model::MonitorModel& m, const ResidualBankDesign& d, unsigned seed)
      : m_(m), d_(d), rng_(seed), P_(Eigen::VectorXd::Zero(m.vehicles())) {
    // Arbitrary start: the consistent start must cope with any positions.
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < m.vehicles(); ++i) P_(i) = -0.75 * i + 0.2 * u(rng_);
  }
  Eigen::VectorXd z() const { return m_.C * P_ + m_.c_z; }
  // Random measured accelerations and a varying exogenous input, so that the test also shows
  // that the residual is blind to them.
  void Inputs(int k, Eigen::VectorXd* O, Eigen::VectorXd* e) {
    std::normal_distribution<double> noise(0.0, 0.3);
    *O = Eigen::VectorXd::NullaryExpr(m_.vehicles(), [&]() { return noise(rng_); });
    const double v_ref = 0.2 + 0.05 * std::sin(0.01 * k);
    *e = m_.Exogenous(v_ref, 2.0 * v_ref + 0.1);
  }
  void Advance(const Eigen::VectorXd& O, const Eigen::VectorXd& e, const Eigen::VectorXd& f) {
    P_ = d_.state_matrix * P_ + d_.input_matrix * O + d_.exogenous_matrix * (e + m_.L * f);
  }

 private:
  const model::MonitorModel& m_;
  const ResidualBankDesign& d_;
  std::mt19937 rng_;
  Eigen::VectorXd P_;
};

// Residuals of the whole bank over `steps` samples for a vehicle fault f(k) = profile(k) e_i.
template <typename Profile>
Eigen::MatrixXd Simulate(const model::MonitorModel& m, const ResidualBankDesign& d, int vehicle,
                         Profile profile, int steps, unsigned seed = 1) {
  DiscretePlatoon plant(m, d, seed);
  ResidualBank bank(d);
  Eigen::MatrixXd r(bank.channels(), steps);
  Eigen::VectorXd O, e, rk(bank.channels()), f = Eigen::VectorXd::Zero(m.vehicles());
  for (int k = 0; k < steps; ++k) {
    plant.Inputs(k, &O, &e);
    bank.Step(plant.z(), O, e, rk);
    r.col(k) = rk;
    if (vehicle >= 0) f(vehicle) = profile(k);
    plant.Advance(O, e, f);
  }
  return r;
}

TEST(ResidualBank, FaultFreeResidualsStayZeroFromAnArbitraryStart) {
  for (bool unequal : {false, true}) {
    const model::MonitorModel m = Platoon(6, unequal);
    const ResidualBankDesign d = DesignMonitorBank(m);
    const Eigen::MatrixXd r = Simulate(
        m, d, -1, [](int) { return 0.0; }, 500);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9);
  }
}

struct Case {
  int n;
  bool unequal;
};

class DiscreteBank : public ::testing::TestWithParam<Case> {};

// Simulated step and ramp faults of each follower: its own residual responds, every other
// residual stays below 1e-9 of it.
TEST_P(DiscreteBank, StepAndRampResponsesAreDecoupled) {
  const Case c = GetParam();
  const model::MonitorModel m = Platoon(c.n, c.unequal);
  const ResidualBankDesign d = DesignMonitorBank(m);
  const int steps = 400, onset = 20;
  for (int i = 1; i < c.n; ++i) {
    const Eigen::MatrixXd step = Simulate(
        m, d, i, [&](int k) { return k >= onset ? 1.0 : 0.0; }, steps, i);
    const Eigen::MatrixXd ramp = Simulate(
        m, d, i, [&](int k) { return k >= onset ? 0.01 * (k - onset) : 0.0; }, steps, i);
    for (const Eigen::MatrixXd* r : {&step, &ramp}) {
      const double diag = r->row(i - 1).cwiseAbs().maxCoeff();
      EXPECT_GT(diag, 0.5);
      for (int j = 0; j < c.n - 1; ++j) {
        if (j == i - 1) continue;
        EXPECT_LE(r->row(j).cwiseAbs().maxCoeff(), 1e-9 * diag)
            << (r == &step ? "step" : "ramp") << " of vehicle " << i << " in r" << j + 1;
      }
    }
    // r_i = 1 − F^{k − onset} for the step.
    const double F = d.channels[i - 1].F(0, 0);
    EXPECT_NEAR(step(i - 1, steps - 1), 1.0 - std::pow(F, steps - 1 - onset), 1e-9);
  }
  // The leader's fault: every residual, gain −1.
  const Eigen::MatrixXd leader = Simulate(
      m, d, 0, [](int) { return 1.0; }, 3000);
  for (int j = 0; j < c.n - 1; ++j) EXPECT_NEAR(leader(j, 2999), -1.0, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Platoons, DiscreteBank,
                         ::testing::Values(Case{3, false}, Case{3, true}, Case{6, false},
                                           Case{6, true}, Case{20, false}, Case{20, true}));

// The transient of r_j to its own step fault decays as e^{λt}: to 1 % in ln(100)/|λ|.
TEST(ResidualBank, OwnStepTransientDecaysAtTheChosenPole) {
  for (double lambda : {-2.0, -5.0}) {
    const model::MonitorModel m = Platoon(3, false);
    ResidualDesignOptions o;
    o.poles = {lambda};
    const ResidualBankDesign d = DesignMonitorBank(m, ChannelSet::kFollowers, o);
    const Eigen::MatrixXd r = Simulate(
        m, d, 1, [](int) { return 1.0; }, 600);
    const double z = std::exp(lambda * 0.01);
    for (int k = 2; k < 100; ++k) {
      EXPECT_NEAR((1.0 - r(0, k + 1)) / (1.0 - r(0, k)), z, 1e-9) << k;
    }
    int k1 = 0;
    while (std::abs(1.0 - r(0, k1)) > 0.01 || k1 == 0) ++k1;
    // The fault enters at sample 0 and is first seen at sample 1: 1 − r_k = z^k.
    EXPECT_NEAR(k1 * 0.01, std::log(100.0) / -lambda, 0.01) << lambda;
  }
}

TEST(ResidualGenerator, MatchesTheBankAndAllocatesNothingPerStep) {
  const model::MonitorModel m = Platoon(10, true);
  const ResidualBankDesign d = DesignMonitorBank(m);
  ResidualBank bank(d);
  ResidualGenerator gen(d, 3);
  DiscretePlatoon plant(m, d, 5);
  Eigen::VectorXd O, e, r(bank.channels()), f = Eigen::VectorXd::Zero(10);
  f(4) = 0.3;  // vehicle 4 = channel 3
  for (int k = 0; k < 200; ++k) {
    plant.Inputs(k, &O, &e);
    const Eigen::VectorXd z = plant.z();
    g_mallocs = 0;
    g_counting = true;
    bank.Step(z, O, e, r);
    const double rj = gen.Step(z, O, e);
    g_counting = false;
    if (kCountsMallocs) {
      EXPECT_EQ(g_mallocs.load(), 0) << "step " << k;
    }
    EXPECT_NEAR(rj, r(3), 1e-12);
    plant.Advance(O, e, f);
  }
  EXPECT_NEAR(r(3), 0.3, 0.01);
  // The counter works: an allocation while counting is seen.
  g_mallocs = 0;
  g_counting = true;
  Eigen::VectorXd probe(1000);
  g_counting = false;
  probe.setZero();
  if (kCountsMallocs) {
    EXPECT_GT(g_mallocs.load(), 0);
  }
}

TEST(ResidualGenerator, RejectsContinuousDesignsInfeasibleChannelsAndWrongSizes) {
  const model::MonitorModel m = Platoon(3, false);
  ResidualDesignOptions continuous;
  continuous.period_s = 0.0;
  try {
    ResidualBank bank(DesignMonitorBank(m, ChannelSet::kFollowers, continuous));
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a discrete design"), std::string::npos);
  }
  const ResidualBankDesign all = DesignMonitorBank(m, ChannelSet::kAllVehicles);
  try {
    ResidualGenerator gen(all, 1);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("Theorem 1 fails"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResidualGenerator(DesignMonitorBank(m), 2), InvalidArgument);
  // Infeasible channels give NaN in a bank.
  ResidualBank bank(all);
  Eigen::VectorXd r(3);
  bank.Step(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), r);
  EXPECT_TRUE(std::isnan(r(0)) && std::isnan(r(1)) && std::isnan(r(2)));
  ResidualGenerator gen(DesignMonitorBank(m), 0);
  EXPECT_THROW(
      gen.Step(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)),
      InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
