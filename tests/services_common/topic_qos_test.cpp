#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

using namespace eprosima::fastdds::dds;

const char* const kTopics[] = {kSensorSampleTopic, kVehicleTruthTopic, kAlarmTopic,
                               kFleetStatusTopic,  kAlarmAckTopic,     kFaultCommandTopic,
                               kPlatoonStartTopic, kRoadsideScanTopic, kClockRequestTopic,
                               kClockReplyTopic,   kRsuCoverageTopic,  kMonitorHandoverTopic};

NodeConfig TestNode(const std::string& profiles_file = "", const std::string& variant = "") {
  NodeConfig c;
  c.domain = 232;
  c.profiles_file = profiles_file;
  c.qos_variant = variant;
  c.name = "topic_qos_test";
  return c;
}

template <class Qos>
void ExpectSamePolicies(const Qos& a, const Qos& b, const std::string& what) {
  EXPECT_EQ(a.reliability().kind, b.reliability().kind) << what;
  EXPECT_EQ(a.durability().kind, b.durability().kind) << what;
  EXPECT_EQ(a.history().kind, b.history().kind) << what;
  EXPECT_EQ(a.history().depth, b.history().depth) << what;
  EXPECT_EQ(a.resource_limits().max_instances, b.resource_limits().max_instances) << what;
  EXPECT_EQ(a.resource_limits().max_samples, b.resource_limits().max_samples) << what;
  EXPECT_EQ(a.resource_limits().max_samples_per_instance,
            b.resource_limits().max_samples_per_instance)
      << what;
  EXPECT_EQ(a.resource_limits().allocated_samples, b.resource_limits().allocated_samples) << what;
  EXPECT_EQ(a.deadline().period, b.deadline().period) << what;
  EXPECT_EQ(a.liveliness().kind, b.liveliness().kind) << what;
  EXPECT_EQ(a.liveliness().lease_duration, b.liveliness().lease_duration) << what;
  EXPECT_EQ(a.endpoint().history_memory_policy, b.endpoint().history_memory_policy) << what;
}

// The shipped profiles hold today's values: the file and the built-in cannot drift apart.
TEST(TopicQosTest, TheShippedProfilesOfEveryTopicAreTheBuiltInQos) {
  DdsNode node(TestNode());
  for (const char* topic : kTopics) {
    const DdsNode::ResolvedQos q = node.TopicQosOf(topic);
    EXPECT_EQ(q.writer_source, std::string("profile ") + topic);
    EXPECT_EQ(q.reader_source, std::string("profile ") + topic);
    const TopicQos builtin = *BuiltinTopicQos(topic);
    ExpectSamePolicies(q.writer, builtin.writer, std::string(topic) + " writer");
    ExpectSamePolicies(q.reader, builtin.reader, std::string(topic) + " reader");
    EXPECT_EQ(q.writer.reliable_writer_qos().times.heartbeatPeriod,
              builtin.writer.reliable_writer_qos().times.heartbeatPeriod)
        << topic;
    EXPECT_EQ(q.writer.liveliness().announcement_period,
              builtin.writer.liveliness().announcement_period)
        << topic;
  }
}

TEST(TopicQosTest, HeartbeatsAreExplicitAndFastOnTheVehicleStreams) {
  DdsNode node(TestNode());
  // docs/NETWORK.md: Fast DDS's 3 s default makes every loss cost seconds.
  EXPECT_EQ(node.TopicQosOf(kSensorSampleTopic).writer.reliable_writer_qos().times.heartbeatPeriod,
            eprosima::fastrtps::Duration_t(0, 50000000));
  EXPECT_EQ(node.TopicQosOf(kAlarmTopic).writer.reliable_writer_qos().times.heartbeatPeriod,
            eprosima::fastrtps::Duration_t(0, 100000000));
}

TEST(TopicQosTest, TheBestEffortVariantChangesTheSamplesReliabilityOnly) {
  DdsNode node(TestNode("", "best_effort"));
  const DdsNode::ResolvedQos samples = node.TopicQosOf(kSensorSampleTopic);
  EXPECT_EQ(samples.writer_source, "profile fdi/sensor_sample.best_effort");
  EXPECT_EQ(samples.writer.reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(samples.reader.reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(samples.reader.liveliness().kind, MANUAL_BY_TOPIC_LIVELINESS_QOS);
  // Topics without the variant keep their own profile.
  const DdsNode::ResolvedQos truth = node.TopicQosOf(kVehicleTruthTopic);
  EXPECT_EQ(truth.writer_source, "profile fdi/vehicle_truth");
  EXPECT_EQ(truth.writer.reliability().kind, RELIABLE_RELIABILITY_QOS);
}

TEST(TopicQosTest, AVariantNoProfileHasIsRefusedNotIgnored) {
  try {
    DdsNode node(TestNode("", "no_such_variant"));
    FAIL() << "a variant without profiles was taken";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("--qos-variant no_such_variant"), std::string::npos)
        << e.what();
  }
}

// A profiles file with participant profiles only: every topic gets the built-in QoS.
TEST(TopicQosTest, AFileWithoutTopicProfilesGivesTheBuiltIn) {
  const std::string file = ::testing::TempDir() + "participants_only.xml";
  std::ofstream(file) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="default"><rtps><name>t</name></rtps></participant>
</profiles></dds>)";
  DdsNode node(TestNode(file));
  const DdsNode::ResolvedQos q = node.TopicQosOf(kSensorSampleTopic);
  EXPECT_EQ(q.writer_source, "built-in");
  EXPECT_EQ(q.reader_source, "built-in");
  ExpectSamePolicies(q.writer, SensorSampleWriterQos(), "writer");
  std::remove(file.c_str());
}

// A tool's own topic (no built-in QoS, no profile, e.g. the latency harness's bench/relay_in):
// the caller's QoS is taken as it is; the other side's defaults are not held against it.
TEST(TopicQosTest, AToolTopicWithOnlyTheCallersQosIsNotRefused) {
  DdsNode node(TestNode());
  auto* topic = node.topic<msg::SensorSamplePubSubType>("bench/relay_in");
  EXPECT_NE(node.CreateWriter(topic, SensorSampleWriterQos()), nullptr);
  EXPECT_NE(node.CreateReader(topic, SensorSampleReaderQos()), nullptr);
}

// A writer in a vehicle's partition and a reader of every vehicle partition of its platoon.
TEST(TopicQosTest, VehiclePartitionsAreNamedPerPlatoonAndVehicle) {
  EXPECT_EQ(VehiclePartition(0, 1), "p0_veh_1");
  EXPECT_EQ(VehiclePartition(3, 12), "p3_veh_12");
  EXPECT_EQ(VehiclePartitionPattern(3), "p3_veh_*");
  DdsNode node(TestNode());
  auto* topic = node.topic<msg::SensorSamplePubSubType>(kSensorSampleTopic);
  EXPECT_NE(node.CreateWriter(topic, SensorSampleWriterQos(), nullptr, VehiclePartition(0, 1)),
            nullptr);
  EXPECT_NE(
      node.CreateReader(topic, SensorSampleReaderQos(), nullptr, {VehiclePartitionPattern(0)}),
      nullptr);
}

// A tester who edits one side only: refused at start with the reason, not silently unmatched.
TEST(TopicQosTest, AWriterProfileThatNoReaderCouldMatchIsRefusedNamingThePolicy) {
  const std::string file = ::testing::TempDir() + "half_edited.xml";
  std::ofstream(file) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="default"><rtps><name>t</name></rtps></participant>
  <data_writer profile_name="fdi/sensor_sample">
    <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
  </data_writer>
</profiles></dds>)";
  DdsNode node(TestNode(file));
  auto* topic = node.topic<msg::SensorSamplePubSubType>(kSensorSampleTopic);
  try {
    node.CreateReader(topic, SensorSampleReaderQos());
    FAIL() << "a reader was created";
  } catch (const InvalidArgument& e) {  // a bad configuration: exit 2
    const std::string m = e.what();
    EXPECT_NE(m.find("fdi/sensor_sample"), std::string::npos) << m;
    EXPECT_NE(m.find("profile fdi/sensor_sample"), std::string::npos) << m;
    EXPECT_NE(m.find("the reader asks for RELIABLE, the writer offers BEST_EFFORT"),
              std::string::npos)
        << m;
  }
  std::remove(file.c_str());
}

TEST(TopicQosTest, WhyNeverMatchFollowsTheRequestOfferRules) {
  DataWriterQos w = AlarmWriterQos();  // TRANSIENT_LOCAL, RELIABLE
  DataReaderQos r = AlarmReaderQos();
  EXPECT_FALSE(WhyNeverMatch(w, r));
  w.durability().kind = VOLATILE_DURABILITY_QOS;  // the console would ask for more
  ASSERT_TRUE(WhyNeverMatch(w, r));
  EXPECT_NE(WhyNeverMatch(w, r)->find("durability"), std::string::npos);
  r.durability().kind = VOLATILE_DURABILITY_QOS;
  EXPECT_FALSE(WhyNeverMatch(w, r));

  DataWriterQos sw = SensorSampleWriterQos();
  DataReaderQos sr = SensorSampleReaderQos();
  EXPECT_FALSE(WhyNeverMatch(sw, sr));
  sw.deadline().period = eprosima::fastrtps::Duration_t(2, 0);  // offers less than asked
  ASSERT_TRUE(WhyNeverMatch(sw, sr));
  EXPECT_NE(WhyNeverMatch(sw, sr)->find("deadline"), std::string::npos);
  sw = SensorSampleWriterQos();
  sw.liveliness().kind = AUTOMATIC_LIVELINESS_QOS;
  ASSERT_TRUE(WhyNeverMatch(sw, sr));
  EXPECT_NE(WhyNeverMatch(sw, sr)->find("liveliness"), std::string::npos);
  // A best-effort reader takes from a reliable writer.
  sw = SensorSampleWriterQos();
  sr.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  EXPECT_FALSE(WhyNeverMatch(sw, sr));
}

}  // namespace
}  // namespace fdi::services
