#include "haul/common/process.h"

#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>
#include <string>
#include <vector>

#include "haul/common/yaml_config.h"

namespace haul {
namespace {

// RunMain on `args` with one required --config flag and `body`; stderr into `err`.
int RunTest(std::vector<std::string> args, const std::function<Outcome(const StopSignal&)>& body,
        std::string* err = nullptr) {
  std::string config;
  Flags flags("haul-test", "--config FILE");
  flags.Text("--config", "FILE", &config, "team file").Require();
  args.insert(args.begin(), "haul-test");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStderr();
  const int code = RunMain(flags, static_cast<int>(argv.size()), argv.data(), body);
  const std::string text = testing::internal::GetCapturedStderr();
  if (err != nullptr) *err = text;
  return code;
}

Outcome Fine(const StopSignal&) { return {kExitOk, "done"}; }

TEST(RunMain, ExitCodesFollowWhatHappened) {
  std::string err;
  EXPECT_EQ(RunTest({"--config", "t"}, Fine, &err), kExitOk);
  EXPECT_EQ(err, "haul-test: exit 0: done\n");
  EXPECT_EQ(RunTest({"--config", "t"}, [](const StopSignal&) { return Outcome(3, "fault"); }), 3);
  EXPECT_EQ(RunTest({"--config", "t"}, [](const StopSignal&) { return Outcome(kExitOk); }, &err), 0);
  EXPECT_EQ(err, "") << "no why, no line";
}

TEST(RunMain, BadFlagsExit2WithTheUsage) {
  std::string err;
  bool ran = false;
  EXPECT_EQ(RunTest({"--config"}, [&ran](const StopSignal&) { ran = true; return Outcome(); }, &err),
            kExitUsage);
  EXPECT_FALSE(ran);
  EXPECT_NE(err.find("haul-test: --config: missing value (FILE)\nusage: haul-test"), std::string::npos)
      << err;
  EXPECT_NE(err.find("haul-test: exit 2: --config: missing value (FILE)\n"), std::string::npos);
}

TEST(RunMain, HelpIsNotAnError) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunTest({"--help"}, Fine), kExitOk);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("usage: haul-test --config FILE"),
            std::string::npos);
}

TEST(RunMain, ThrowsBecomeExitCodes) {
  std::string err;
  EXPECT_EQ(RunTest({"--config", "t"}, [](const StopSignal&) -> Outcome {
              throw ConfigError("team.yaml: robots[0].id: expected 1..65535, got 0");
            }, &err), kExitUsage);
  EXPECT_EQ(err, "haul-test: exit 2: team.yaml: robots[0].id: expected 1..65535, got 0\n");
  EXPECT_EQ(RunTest({"--config", "t"}, [](const StopSignal&) -> Outcome {
              throw UsageError("--can: no bus vcan9");
            }), kExitUsage);
  EXPECT_EQ(RunTest({"--config", "t"}, [](const StopSignal&) -> Outcome {
              throw std::runtime_error("DDS: no participant");
            }, &err), kExitRuntime);
  EXPECT_EQ(err, "haul-test: exit 1: DDS: no participant\n");
}

TEST(StopSignal, RecordsSigtermAndSigint) {
  const StopSignal& stop = StopSignal::Install();
  EXPECT_FALSE(stop.Requested());
  std::raise(SIGTERM);
  EXPECT_EQ(stop.Received(), SIGTERM);
  std::raise(SIGINT);
  EXPECT_EQ(stop.Received(), SIGINT);
}

}  // namespace
}  // namespace haul
