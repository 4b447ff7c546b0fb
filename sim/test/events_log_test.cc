#include "haul/sim/events_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

namespace haul::sim {
namespace {

std::string Temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(EventsLog, OneWriterOneReaderRoundTrip) {
  const SimEvent start{0.0, "start", {{"wall_ns", "1766374800123456789"}}};
  const SimEvent error{1.0, "event", {{"type", "controller_error"}, {"robot", "2"}, {"side", "left"}}};
  const SimEvent odd{2.5, "note", {{"text", "a \"quoted\" \\ word"}, {"bits", "0x00000100"},
                                   {"empty", ""}, {"long", std::string(100, 'a')}, {"zeros", "007"}}};
  EXPECT_EQ(EventJsonLine(error),
            "{\"t_s\": 1.000, \"kind\": \"event\", \"type\": \"controller_error\", \"robot\": 2, "
            "\"side\": \"left\"}\n");
  const std::string path =
      Temp("events.log", EventJsonLine(start) + EventJsonLine(error) + EventJsonLine(odd));
  const EventsLog log = ReadEventsLog(path);
  EXPECT_EQ(log.start_wall_ns, 1766374800123456789);
  ASSERT_EQ(log.events.size(), 2u);
  EXPECT_DOUBLE_EQ(log.events[0].t_s, 1.0);
  EXPECT_EQ(log.events[0].Text(), "event controller_error robot=2 side=left");
  EXPECT_EQ(log.events[0].Field("robot"), "2");
  EXPECT_EQ(log.events[0].Field("missing"), "");
  EXPECT_EQ(log.events[1].Field("text"), "a \"quoted\" \\ word");
  EXPECT_EQ(log.events[1].Field("bits"), "0x00000100");
  EXPECT_EQ(log.events[1].Field("empty"), "");  // values come back as written
  EXPECT_EQ(log.events[1].Field("long"), std::string(100, 'a'));
  EXPECT_EQ(log.events[1].Field("zeros"), "007");  // not a JSON number: a string
  EXPECT_EQ(ReadEventsLogStart(path), 1766374800123456789);
}

TEST(EventsLog, ALineStillBeingWrittenWaits) {
  const std::string path = Temp("torn.log", "{\"t_s\": 0.000, \"kind\": \"start\", \"wall_ns\": 5}\n"
                                            "{\"t_s\": 1.0, \"kind\": \"ev");
  EXPECT_EQ(ReadEventsLog(path).events.size(), 0u);
  EXPECT_EQ(ReadEventsLogStart(Temp("starting.log", "{\"t_s\": 0.000, \"kind\"")), 0);
  EXPECT_EQ(ReadEventsLogStart(::testing::TempDir() + "/no-such.log"), 0);
}

TEST(EventsLog, ALineThatIsNoEventIsNamed) {
  const std::string path = Temp("bad.log", "0.000 start wall_ns=5\n");
  try {
    ReadEventsLog(path);
    FAIL() << "read an old-style line";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace haul::sim
