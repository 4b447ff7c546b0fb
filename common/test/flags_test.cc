#include "haul/common/flags.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "haul/common/stats.h"

namespace haul {
namespace {

struct Options {
  std::string config;
  int domain = -1;
  double seconds = 0.0;
  bool dry_run = false;
  std::vector<std::string> extra;
};

Flags MakeFlags(Options* o) {
  Flags flags("haul-test", "--config FILE [--domain ID]");
  flags.Text("--config", "FILE", &o->config, "team file").Require()
      .Integer("--domain", "ID", &o->domain, {0, 232, ""}, "DDS domain")
      .Number("--max-duration-s", "S", &o->seconds, {0.001, 1e6, "s"}, "time limit")
      .Switch("--dry-run", &o->dry_run, "print, do not send")
      .Texts("--arg", "ARG", &o->extra, "passed on\n(once per argument)");
  return flags;
}

std::string ErrorOf(const std::vector<std::string>& args) {
  Options o;
  Flags flags = MakeFlags(&o);
  try {
    flags.Parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Flags, ReadsEveryKindOfFlag) {
  Options o;
  Flags flags = MakeFlags(&o);
  ASSERT_TRUE(flags.Parse({"--config", "t.yaml", "--domain", "7", "--max-duration-s", "2.5",
                           "--dry-run", "--arg", "--x", "--arg", "y"}));
  EXPECT_EQ(o.config, "t.yaml");
  EXPECT_EQ(o.domain, 7);
  EXPECT_DOUBLE_EQ(o.seconds, 2.5);
  EXPECT_TRUE(o.dry_run);
  EXPECT_EQ(o.extra, (std::vector<std::string>{"--x", "y"}));
  EXPECT_TRUE(flags.Given("--domain"));
  EXPECT_FALSE(MakeFlags(&o).Given("--domain"));
}

TEST(Flags, ErrorsNameTheFlagAndTheValue) {
  EXPECT_EQ(ErrorOf({"--config", "t", "--domain", "1.5"}),
            "--domain: expected a whole number in 0..232, got '1.5'");
  EXPECT_EQ(ErrorOf({"--config", "t", "--domain", "233"}),
            "--domain: expected a whole number in 0..232, got '233'");
  EXPECT_EQ(ErrorOf({"--config", "t", "--domain", "99999999999999999999"}),
            "--domain: expected a whole number in 0..232, got '99999999999999999999'");
  EXPECT_EQ(ErrorOf({"--config", "t", "--domain", std::string(309, '9')}),
            "--domain: expected a whole number in 0..232, got '" + std::string(32, '9') +
                "...' (309 characters)");
  EXPECT_EQ(ErrorOf({"--config", "t", "--max-duration-s", "nan"}),
            "--max-duration-s: expected a number in 0.001..1e+06 s, got 'nan'");
  EXPECT_EQ(ErrorOf({"--config", "t", "--max-duration-s", "1e400"}),
            "--max-duration-s: expected a number in 0.001..1e+06 s, got '1e400'");
  EXPECT_EQ(ErrorOf({"--config", "t", "--bogus"}), "unknown flag '--bogus'");
  EXPECT_EQ(ErrorOf({"--config"}), "--config: missing value (FILE)");
  EXPECT_EQ(ErrorOf({"--config", ""}), "--config: expected FILE, got ''");
  EXPECT_EQ(ErrorOf({"--domain", "3"}), "--config FILE is required");
  EXPECT_EQ(ErrorOf({"--config", "a", "--config", "b"}), "--config: given twice (the second time 'b')");
  EXPECT_EQ(ErrorOf({"--config", "t", "stray"}), "unknown flag 'stray'");
}

TEST(Flags, HelpStopsBeforeAnyCheck) {
  Options o;
  Flags flags = MakeFlags(&o);
  EXPECT_FALSE(flags.Parse({"--domain", "oops", "-h"}));
  EXPECT_FALSE(flags.Parse({"--help"}));
}

TEST(Flags, UsageListsEveryFlag) {
  Options o;
  const std::string usage = MakeFlags(&o).Footer("exit: 0 done\n").Usage();
  EXPECT_EQ(usage,
            "usage: haul-test --config FILE [--domain ID]\n"
            "  --config FILE       team file\n"
            "  --domain ID         DDS domain\n"
            "  --max-duration-s S  time limit\n"
            "  --dry-run           print, do not send\n"
            "  --arg ARG           passed on\n"
            "                      (once per argument)\n"
            "  --help              this text\n"
            "exit: 0 done\n");
}

TEST(Flags, OperandsWhenAsked) {
  std::vector<std::string> operands;
  bool quiet = false;
  Flags flags("haul-test", "[--quiet] FILE...");
  flags.Switch("--quiet", &quiet, "say less").Operands("FILE", &operands);
  ASSERT_TRUE(flags.Parse({"a", "--quiet", "b"}));
  EXPECT_TRUE(quiet);
  EXPECT_EQ(operands, (std::vector<std::string>{"a", "b"}));
}

TEST(Flags, CustomReadersSayWhatIsWrong) {
  double v = 0.0;
  Flags flags("haul-test", "--twist V,W");
  flags.Custom("--twist", "V,W", [&v](const std::string& text) {
    return text == "0.1,0" ? (v = 0.1, std::string()) : "expected V,W, got '" + text + "'";
  }, "a twist");
  EXPECT_TRUE(flags.Parse({"--twist", "0.1,0"}));
  EXPECT_DOUBLE_EQ(v, 0.1);
  EXPECT_THROW(flags.Parse({"--twist", "x"}), UsageError);
}

TEST(ParseWhole, AcceptsOnlyDigits) {
  long long v = 0;
  std::string error;
  EXPECT_TRUE(ParseWhole("-12", {-100, 100, ""}, &v, &error));
  EXPECT_EQ(v, -12);
  for (const char* bad : {"", "+", "1e3", "0x10", " 1", "1 ", "12a"}) {
    EXPECT_FALSE(ParseWhole(bad, {-100, 10000, ""}, &v, &error)) << bad;
  }
}

TEST(Quantile, NearestRank) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_DOUBLE_EQ(Quantile({3, 1, 2}, 0.5), 2);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 1.0), 4);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.0), 1);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 0.9), 10);
}

}  // namespace
}  // namespace haul
