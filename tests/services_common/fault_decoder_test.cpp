// DecodeFault: a fault command's fields (fdi/fault_command, a logged fault, the console's
// options) make a fault or a clear, or a specific reason why not.
#include "fdi/services/fault_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

FaultFields Fault(const char* component, const char* kind, std::optional<double> value) {
  FaultFields f;
  f.component = component;
  f.kind = kind;
  f.value = value;
  return f;
}

// The reason DecodeFault gives, "" if it decodes.
std::string Why(const FaultFields& f, double now_s = 12.0, const FaultFieldNames& names = {}) {
  const DecodedFault d = DecodeFault(f, 1, now_s, names);
  EXPECT_EQ(static_cast<bool>(d), d.error.empty()) << d.error;
  return d.error;
}

TEST(FaultDecoder, AFaultStartsNowAndLastsForeverUnlessTold) {
  const DecodedFault d = DecodeFault(Fault("ir_front", "bias", -0.08), 1, 12.5);
  ASSERT_TRUE(d) << d.error;
  const FaultAction& a = *d.action;
  EXPECT_FALSE(a.clear);
  EXPECT_EQ(a.fault.vehicle, 1);
  EXPECT_EQ(a.fault.component, sim::Component::kIrFront);
  EXPECT_EQ(a.fault.kind, sim::FaultKind::kBias);
  EXPECT_EQ(a.fault.value, -0.08);
  EXPECT_EQ(a.fault.start_s, 12.5);
  EXPECT_EQ(a.fault.end_s, sim::kForever);

  FaultFields timed = Fault("gyro", "drift", 0.01);
  timed.start_s = 20.0;
  timed.end_s = 30.0;
  const DecodedFault t = DecodeFault(timed, 2, 12.5);
  ASSERT_TRUE(t) << t.error;
  EXPECT_EQ(t.action->fault.start_s, 20.0);
  EXPECT_EQ(t.action->fault.end_s, 30.0);
  EXPECT_EQ(t.action->fault.vehicle, 2);
}

TEST(FaultDecoder, OnlyStuckAndDropoutGoWithoutAValue) {
  EXPECT_EQ(Why(Fault("gps", "stuck", std::nullopt)), "");
  EXPECT_EQ(Why(Fault("actuator", "dropout", std::nullopt)), "");
  for (const char* kind : {"bias", "gain", "drift", "noise"}) {
    EXPECT_EQ(Why(Fault("ir_rear", kind, std::nullopt)),
              std::string("a ") + kind + " fault needs a value");
  }
  const DecodedFault stuck = DecodeFault(Fault("gyro", "stuck", 0.5), 1, 0.0);
  ASSERT_TRUE(stuck);
  EXPECT_EQ(stuck.action->fault.value, 0.5);  // frozen at 0.5, not at the last output
}

TEST(FaultDecoder, UnknownNamesAreRefusedWithTheKnownOnes) {
  EXPECT_EQ(Why(Fault("radar", "bias", 1.0)),
            "unknown component 'radar' (" + sim::ComponentNames() + ")");
  EXPECT_EQ(Why(Fault("ir_front", "wobble", 1.0)),
            "unknown fault kind 'wobble' (" + sim::FaultKindNames() + ")");
  EXPECT_EQ(Why(Fault("", "bias", 1.0)),
            "a fault needs a component (" + sim::ComponentNames() + ")");
}

TEST(FaultDecoder, AClearNamesAComponentOrEveryOne) {
  FaultFields all;
  all.clear = true;
  all.kind = "ignored";
  const DecodedFault every = DecodeFault(all, 1, 0.0);
  ASSERT_TRUE(every);
  EXPECT_TRUE(every.action->clear);
  EXPECT_FALSE(every.action->component.has_value());
  FaultFields one = all;
  one.component = "encoder_left";
  const DecodedFault d = DecodeFault(one, 1, 0.0);
  ASSERT_TRUE(d);
  EXPECT_EQ(d.action->component, sim::Component::kEncoderLeft);
  one.component = "radar";
  EXPECT_NE(Why(one).find("unknown component 'radar'"), std::string::npos);
}

TEST(FaultDecoder, AnEndMustFollowTheStart) {
  FaultFields f = Fault("ir_front", "bias", 1.0);
  f.start_s = 20.0;
  f.end_s = 20.0;
  EXPECT_EQ(Why(f), "the end (20 s) must be after the start (20 s)");
  f.start_s.reset();  // starts now, at 25 s: past its end
  EXPECT_EQ(Why(f, 25.0), "the end (20 s) must be after the start (25 s)");
  // Where now is not known (the console), an end is checked against a given start only.
  EXPECT_EQ(Why(f, -sim::kForever), "");
}

TEST(FaultDecoder, TheConsoleNamesItsOptionsAndGivenNumbersMustBeFinite) {
  const FaultFieldNames options{"--value", "--start", "--end"};
  EXPECT_EQ(Why(Fault("ir_front", "bias", std::nullopt), 0.0, options),
            "a bias fault needs --value");
  EXPECT_EQ(Why(Fault("ir_front", "bias", kNan), 0.0, options), "--value must be a finite number");
  FaultFields f = Fault("ir_front", "bias", 1.0);
  f.start_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Why(f, 0.0, options), "--start must be a finite number");
  f.start_s = 10.0;
  f.end_s = 5.0;
  EXPECT_EQ(Why(f, -sim::kForever, options), "--end (5 s) must be after --start (10 s)");
}

TEST(FaultDecoder, OnTheWireANumberThatIsNotFiniteIsNotGiven) {
  msg::FaultCommand c;
  c.component_name("ir_front");
  c.kind("stuck");
  c.value(kNan);
  c.start_s(std::numeric_limits<double>::infinity());
  c.end_s(kNan);
  const FaultFields f = FieldsOf(c);
  EXPECT_FALSE(f.value || f.start_s || f.end_s);
  const DecodedFault d = DecodeFault(f, 1, 7.0);
  ASSERT_TRUE(d) << d.error;
  EXPECT_EQ(d.action->fault.start_s, 7.0);
  EXPECT_EQ(d.action->fault.end_s, sim::kForever);

  msg::LoggedFault w;
  w.component_name("gyro");
  w.kind("gain");
  w.value(1.5);
  w.start_s(3.0);
  w.end_s(-std::numeric_limits<double>::infinity());
  const FaultFields g = FieldsOf(w);
  EXPECT_EQ(g.component, "gyro");
  EXPECT_EQ(g.kind, "gain");
  EXPECT_EQ(g.value, 1.5);
  EXPECT_EQ(g.start_s, 3.0);
  EXPECT_FALSE(g.end_s);
}

}  // namespace
}  // namespace fdi::services
