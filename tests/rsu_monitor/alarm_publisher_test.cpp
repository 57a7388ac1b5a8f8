// AlarmPublisher: ids and per-id sequence numbers, diagnoses latched, the alarms beside a
// vehicle whose data is absent suppressed, and a clear whose raise was suppressed suppressed too;
// a diagnosis is never dropped: one concluded while its vehicle is absent waits for it.
#include "alarm_publisher.hpp"

#include <gtest/gtest.h>

#include "fdi/services/conversions.hpp"

namespace fdi::services {
namespace {

using decision::EventType;

class AlarmPublisherTest : public ::testing::Test {
 protected:
  AlarmPublisher p_{0, "run1", [this](msg::Alarm& a) { sent_.push_back(a); }};
  std::vector<msg::Alarm> sent_;
  std::function<bool(int)> nobody_ = [](int) { return false; };
};

TEST_F(AlarmPublisherTest, ChangesOfOneAlarmAreNumberedInOrder) {
  p_.PublishEvent(decision::SystemAlarmChange(10, true, "r1", 0, 0.1, 0.05), nobody_, 5);
  p_.PublishEvent(decision::SystemAlarmChange(11, true, "r2", 1, 0.1, 0.05), nobody_, 6);
  EXPECT_TRUE(p_.active("p0/system/r1"));
  p_.PublishEvent(decision::SystemAlarmChange(12, false, "r1", 0, 0.01, 0.05), nobody_, 7);
  EXPECT_FALSE(p_.active("p0/system/r1"));
  ASSERT_EQ(sent_.size(), 3u);
  EXPECT_EQ(sent_[0].alarm_id(), "p0/system/r1");
  EXPECT_EQ(sent_[0].seq(), 1u);
  EXPECT_EQ(sent_[1].seq(), 1u);
  EXPECT_EQ(sent_[2].alarm_id(), "p0/system/r1");
  EXPECT_EQ(sent_[2].seq(), 2u);
  EXPECT_EQ(sent_[2].state(), msg::STATE_CLEARED);
  EXPECT_EQ(sent_[2].event(), msg::EVENT_ALARM_CLEARED);
  EXPECT_EQ(sent_[2].monitor_run(), "run1");
  EXPECT_EQ(sent_[2].source_stamp_ns(), 7);
  EXPECT_EQ(p_.published(), 3u);
}

TEST_F(AlarmPublisherTest, TheAlarmsBesideAnAbsentVehicleAreSuppressed) {
  auto absent1 = [](int v) { return v == 1; };
  // Spacing d0 lies between vehicles 0 and 1; d1 between 1 and 2: both touch vehicle 1.
  EXPECT_FALSE(p_.PublishEvent(decision::SystemAlarmChange(1, true, "r1", 0, 0, 0), absent1, 0));
  EXPECT_FALSE(p_.PublishEvent(decision::SystemAlarmChange(1, true, "r2", 1, 0, 0), absent1, 0));
  EXPECT_FALSE(p_.PublishEvent(decision::ComponentAlarmChange(1, true, 1, "R2", 0, 0), absent1, 0));
  EXPECT_FALSE(p_.PublishEvent(decision::SensorDataChange(1, 1, "gps", "missing"), absent1, 0));
  EXPECT_TRUE(p_.PublishEvent(decision::ComponentAlarmChange(1, true, 2, "R2", 0, 0), absent1, 0));
  EXPECT_EQ(p_.suppressed(), 4u);
  ASSERT_EQ(sent_.size(), 1u);
  EXPECT_EQ(sent_[0].alarm_id(), "p0/component/v2/R2");
}

TEST_F(AlarmPublisherTest, AClearWhoseRaiseWasSuppressedIsSuppressedToo) {
  auto absent = [](int v) { return v == 1; };
  p_.PublishEvent(decision::SystemAlarmChange(1, true, "r1", 0, 0, 0), absent, 0);
  EXPECT_FALSE(p_.PublishEvent(decision::SystemAlarmChange(2, false, "r1", 0, 0, 0), nobody_, 0));
  EXPECT_TRUE(sent_.empty());
}

TEST_F(AlarmPublisherTest, DiagnosesAreLatchedAndCommunicationIsNeverSuppressed) {
  decision::FdiEvent d;
  d.type = EventType::kDiagnosis;
  d.vehicle = 1;
  d.spacing = 0;
  d.component = "ir_front";
  EXPECT_TRUE(p_.PublishEvent(d, nobody_, 0));
  EXPECT_FALSE(p_.active("p0/diagnosis/v1/ir_front")) << "a diagnosis has no clear to wait for";
  EXPECT_EQ(sent_.back().state(), msg::STATE_RAISED);
  p_.PublishCommunication(
      decision::CommunicationChange(3.0, EventType::kCommunicationLost, 1, "vehicle 1 silent"));
  EXPECT_TRUE(p_.active("p0/communication/v1"));
  EXPECT_EQ(sent_.back().level(), msg::LEVEL_COMMUNICATION);
  p_.PublishCommunication(
      decision::CommunicationChange(4.0, EventType::kCommunicationRestored, 1, "back"));
  EXPECT_FALSE(p_.active("p0/communication/v1"));
  EXPECT_EQ(sent_.back().seq(), 2u);
  EXPECT_EQ(sent_.back().state(), msg::STATE_CLEARED);
}

TEST_F(AlarmPublisherTest, ADiagnosisOfAnAbsentVehicleWaitsForItAndIsPublishedOnce) {
  decision::FdiEvent d;
  d.type = EventType::kDiagnosis;
  d.vehicle = 2;
  d.spacing = 1;  // between vehicles 1 and 2
  d.component = "encoder_right";
  bool v1_absent = false, v2_absent = true;
  auto absent = [&](int v) { return (v == 1 && v1_absent) || (v == 2 && v2_absent); };
  EXPECT_FALSE(p_.PublishEvent(d, absent, 7));
  EXPECT_TRUE(sent_.empty());
  EXPECT_EQ(p_.suppressed(), 0u) << "deferred, not suppressed";
  EXPECT_EQ(p_.deferred(), 1u);
  p_.PublishDeferred(absent, 8);
  EXPECT_TRUE(sent_.empty()) << "vehicle 2 still absent";
  v2_absent = false, v1_absent = true;
  p_.PublishDeferred(absent, 9);
  EXPECT_TRUE(sent_.empty()) << "vehicle 1, on the other side of spacing d1, absent";
  v1_absent = false;
  p_.PublishDeferred(absent, 10);
  ASSERT_EQ(sent_.size(), 1u);
  EXPECT_EQ(sent_[0].alarm_id(), "p0/diagnosis/v2/encoder_right");
  EXPECT_EQ(sent_[0].source_stamp_ns(), 10);
  p_.PublishDeferred(absent, 11);
  EXPECT_EQ(sent_.size(), 1u) << "published once";
}

}  // namespace
}  // namespace fdi::services
