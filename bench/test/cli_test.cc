// haul-bench's command line, its JSON writer and its report.
#include "haul/bench/cli.h"
#include "run_cli.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "haul/common/json_writer.h"

namespace haul::bench {
namespace {

using cli_testing::Cli;
using cli_testing::Outcome;

const std::string kExp2 = std::string(HAUL_SCENARIO_DIR) + "/exp2_gazebo.yaml";

TEST(JsonWriter, WritesNestedValuesWithCommasAndEscapes) {
  JsonWriter w;
  w.BeginObject().Key("a").Integer(1).Key("s").String("q\"\\\n").Key("x").BeginArray();
  w.Number(0.5).Bool(true).Null().Number(1.0 / 0.0).EndArray().Key("o").BeginObject().EndObject();
  w.EndObject();
  EXPECT_EQ(w.str(), R"({"a":1,"s":"q\"\\\n","x":[0.5,true,null,null],"o":{}})");
}

TEST(Cli, HelpDocumentsEveryFlag) {
  const Outcome o = Cli({"--help"});
  EXPECT_EQ(o.code, kExitOk);
  for (const char* flag : {"--scenario", "--method", "--json", "--steps", "--loop", "--repeat", "--quiet",
                           "--robots", "--repeats"}) {
    EXPECT_NE(o.out.find(flag), std::string::npos) << flag;
  }
}

TEST(Cli, UnknownFlagsAndBadValuesExitWithTwo) {
  Outcome o = Cli({"run", "--scenario", kExp2, "--fast"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("unknown flag '--fast'"), std::string::npos) << o.err;
  o = Cli({"run", "--scenario", kExp2, "--method", "mpc"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("--method: unknown method 'mpc' (known: fg, mpc-c-g, mpc-c-gf, mpc-p-g, mpc-p-gf)"), std::string::npos) << o.err;
  o = Cli({"run", "--scenario", kExp2, "--steps", "ten"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("--steps: expected a whole number in 1..10000 steps, got 'ten'"), std::string::npos);
  o = Cli({"run", "--scenario"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("--scenario: missing value (FILE)"), std::string::npos);
  o = Cli({"run"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("--scenario FILE is required"), std::string::npos);
  o = Cli({"fly"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("unknown command 'fly'"), std::string::npos);
  o = Cli({"run", "--scenario", "/nonexistent.yaml"});
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_NE(o.err.find("/nonexistent.yaml"), std::string::npos);
}

TEST(Cli, RunPrintsTheTableAndWritesTheStableJsonKeys) {
  const std::string json_path = ::testing::TempDir() + "/haul_bench_cli_test.json";
  const Outcome o = Cli({"run", "--scenario", kExp2, "--json", json_path, "--quiet"});
  ASSERT_EQ(o.code, kExitOk) << o.err;
  EXPECT_NE(o.out.find("distance to goal (m)"), std::string::npos);
  EXPECT_TRUE(o.err.empty()) << o.err;  // --quiet
  std::ifstream file(json_path);
  const std::string json((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"scenario\":\"exp2_gazebo\"", "\"method\":\"fg\"", "\"robots\":4", "\"obstacles\":0",
        "\"steps\":20", "\"reached_goal\":true",
        "\"distance_to_goal_m\":", "\"avg_deviation_m\":", "\"max_inter_robot_error_m\":",
        "\"mean_inter_robot_error_m\":", "\"path_length_m\":", "\"min_clearance_m\":null",
        "\"collision_free\":true", "\"solves\":20", "\"solve_time_ms\":{\"median\":", "\"p90\":",
        "\"max\":", "\"total\":", "\"path\":[[0,0,0],"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json.substr(0, 400);
  }
  std::remove(json_path.c_str());
}

TEST(Cli, StepsOverrideChangesTheHorizon) {
  const Outcome o = Cli({"run", "--scenario", kExp2, "--steps", "7", "--quiet"});
  ASSERT_EQ(o.code, kExitOk) << o.err;
  EXPECT_NE(o.out.find("N = 7"), std::string::npos) << o.out;
}

TEST(Cli, MappingBenchmarkReportsNanosecondsPerRobot) {
  const Outcome o = Cli({"mapping", "--robots", "16", "--repeats", "10"});
  ASSERT_EQ(o.code, kExitOk) << o.err;
  EXPECT_NE(o.out.find("16 robots"), std::string::npos);
  EXPECT_NE(o.out.find("ns/robot"), std::string::npos);
}

}  // namespace
}  // namespace haul::bench
