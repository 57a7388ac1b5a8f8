#include "fdi/services/discovered_writers.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "discovery_fakes.hpp"

namespace fdi::services {
namespace {

using discovery_fakes::Announce;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

// A writer GUID made up from one number (no participant needed).
GUID_t Guid(std::uint8_t n) { return discovery_fakes::WriterGuid(n); }

TEST(DiscoveredWritersTest, AWriterSpeaksForAVehicleOnlyFromExactlyItsPartition) {
  DiscoveredWriters writers;
  Announce(&writers, Guid(1), {"p0_veh_1"});
  Announce(&writers, Guid(2), {"p0_veh_1", "p0_veh_2"});  // two partitions: no single vehicle
  Announce(&writers, Guid(3), {});                        // the default partition
  Announce(&writers, Guid(4), {"p0_veh_*"});              // a wildcard is not a vehicle
  EXPECT_TRUE(writers.WritesOnlyIn(Guid(1), "p0_veh_1"));
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(1), "p0_veh_2"));  // vehicle 1 claiming vehicle 2
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(2), "p0_veh_2"));
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(3), "p0_veh_1"));
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(4), "p0_veh_1"));
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(9), "p0_veh_1"));  // never discovered
  EXPECT_EQ(writers.PartitionsOf(Guid(2)), "p0_veh_1;p0_veh_2");
  EXPECT_EQ(writers.PartitionsOf(Guid(3)), "(default partition)");
  EXPECT_EQ(writers.PartitionsOf(Guid(9)), "?");
}

TEST(DiscoveredWritersTest, ARemovedWriterIsForgottenAndAChangedOneReread) {
  DiscoveredWriters writers;
  Announce(&writers, Guid(1), {"p0_veh_1"});
  Announce(&writers, Guid(1), {"p0_veh_2"}, WriterDiscoveryInfo::CHANGED_QOS_WRITER);
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(1), "p0_veh_1"));
  EXPECT_TRUE(writers.WritesOnlyIn(Guid(1), "p0_veh_2"));
  Announce(&writers, Guid(1), {"p0_veh_2"}, WriterDiscoveryInfo::REMOVED_WRITER);
  EXPECT_FALSE(writers.WritesOnlyIn(Guid(1), "p0_veh_2"));
}

}  // namespace
}  // namespace fdi::services
