#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "haul/common/dds.h"

namespace haul::dds {
namespace {

std::string WriteProfiles(const std::string& name, const std::string& nanosec) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="robot_status_writer"><qos><liveliness><kind>MANUAL_BY_TOPIC</kind>
    <lease_duration><sec>0</sec><nanosec>)" + nanosec + R"(</nanosec></lease_duration></liveliness></qos></data_writer>
</profiles></dds>
)";
  return path;
}

TEST(WriterLivelinessLease, ReadsTheProfileOfTheFileItIsGiven) {
  EXPECT_NEAR(*WriterLivelinessLeaseS(HAUL_DDS_PROFILES_FILE, "robot_status_writer"), 0.3, 1e-12);
  EXPECT_NEAR(*WriterLivelinessLeaseS(HAUL_DDS_PROFILES_FILE, "robot_command_writer"), 0.5, 1e-12);
  // Another file with a profile of the same name: its own lease, not the first file's (Fast
  // DDS's profile table keeps the first one of a name for the whole process).
  const std::string other = WriteProfiles("other_profiles.xml", "700000000");
  EXPECT_NEAR(*WriterLivelinessLeaseS(other, "robot_status_writer"), 0.7, 1e-12);
  EXPECT_FALSE(WriterLivelinessLeaseS(other, "robot_command_writer").has_value());
  EXPECT_THROW(WriterLivelinessLeaseS(other + ".missing", "robot_status_writer"), DdsError);
}

}  // namespace
}  // namespace haul::dds
