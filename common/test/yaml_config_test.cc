#include "haul/common/yaml_config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace haul {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlNode, MissingFileIsNamed) {
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadFile("/nonexistent/team.yaml"); }),
            "/nonexistent/team.yaml: cannot open file (does it exist and is it readable?)");
}

TEST(YamlNode, EmptyAndCommentOnlyFilesAreRejected) {
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("", "a.yaml"); }), "a.yaml: file is empty");
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("# nothing\n", "a.yaml"); }),
            "a.yaml: file is empty");
}

TEST(YamlNode, SyntaxErrorGivesLineAndColumn) {
  const std::string e = ErrorOf([] { YamlNode::LoadString("a: [1, 2\nb: 3\n", "s.yaml"); });
  EXPECT_EQ(e.rfind("s.yaml: YAML syntax error at line ", 0), 0u) << e;
}

TEST(YamlNode, NumbersAreCheckedWithKeyPathAndValue) {
  const YamlNode root = YamlNode::LoadString(
      "robots:\n  - {r: 0.03}\n  - {r: -0.03}\n  - {r: .nan}\n  - {r: abc}\n", "team.yaml");
  const auto robots = root.Child("robots").Elements();
  EXPECT_DOUBLE_EQ(robots[0].PositiveNumber("r"), 0.03);
  EXPECT_EQ(ErrorOf([&] { robots[1].PositiveNumber("r"); }),
            "team.yaml: robots[1].r: expected a positive number, got -0.03");
  EXPECT_EQ(ErrorOf([&] { robots[2].Number("r"); }),
            "team.yaml: robots[2].r: expected a finite number, got .nan");
  EXPECT_EQ(ErrorOf([&] { robots[3].Number("r"); }),
            "team.yaml: robots[3].r: expected a number, got abc");
  EXPECT_EQ(ErrorOf([&] { robots[0].Number("missing"); }),
            "team.yaml: robots[0].missing: missing required key");
}

TEST(YamlNode, UnknownKeysAreRejectedWithTheAllowedList) {
  const YamlNode root = YamlNode::LoadString("a: 1\nwheel_radus_m: 2\n", "t.yaml");
  EXPECT_EQ(ErrorOf([&] {
              root.ExpectKeys({"a", "wheel_radius_m"});
            }),
            "t.yaml: wheel_radus_m: unknown key (allowed here: a, wheel_radius_m)");
  EXPECT_EQ(ErrorOf([&] { root.ExpectKeys({"a", "wheel_radus_m"}); }), "(no error)");
}

TEST(YamlNode, WrongTypesAreNamed) {
  const YamlNode root = YamlNode::LoadString("a: [1, 2]\nb: {c: 1}\nn: 3.5\nf: yes\n", "t.yaml");
  EXPECT_EQ(ErrorOf([&] { root.Number("a"); }), "t.yaml: a: expected a number, got a sequence");
  EXPECT_EQ(ErrorOf([&] { root.Child("b").AsNumbers(3); }),
            "t.yaml: b: expected a list of 3 numbers, got a map");
  EXPECT_EQ(ErrorOf([&] { root.Child("a").AsNumbers(3); }),
            "t.yaml: a: expected a list of 3 numbers, got a sequence of 2");
  EXPECT_EQ(ErrorOf([&] { root.Child("n").AsInteger(); }),
            "t.yaml: n: expected an integer, got 3.5");
  EXPECT_TRUE(root.BoolOr("f", false));
  EXPECT_DOUBLE_EQ(root.NumberOr("zz", 7.0), 7.0);
}

TEST(ResolveRelativeTo, JoinsRelativePathsToTheFilesFolder) {
  EXPECT_EQ(ResolveRelativeTo("cfg/team.yaml", "../dds/p.xml"), "cfg/../dds/p.xml");
  EXPECT_EQ(ResolveRelativeTo("team.yaml", "p.xml"), "p.xml");
  EXPECT_EQ(ResolveRelativeTo("cfg/team.yaml", "/etc/haul/p.xml"), "/etc/haul/p.xml");
  EXPECT_EQ(ResolveRelativeTo("cfg/team.yaml", ""), "");
}

TEST(YamlNode, TopLevelMustBeAMap) {
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("- 1\n- 2\n", "t.yaml"); }),
            "t.yaml: (top level): expected a map at the top level, got a sequence");
}

// ---- issue 19, messages ----

TEST(YamlNode, ADirectoryIsNamedAsOne) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(ErrorOf([&] { YamlNode::LoadFile(dir); }),
            dir + ": is a directory, expected a YAML file");
}

TEST(YamlNode, CrOnlyLineEndsAreNamedNotCalledEmpty) {
  // A file saved with classic Mac line ends: its first line is a comment, so yaml-cpp saw
  // nothing but that comment.
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("# team\rpayload: {mocap_body: p}\r", "a.yaml"); }),
            "a.yaml: has line ends that are a carriage return alone (CR, classic Mac OS); save it "
            "with LF (or CRLF) line ends");
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("a: 1\r\nb: 2\r\n", "a.yaml"); }), "(no error)");
}

TEST(YamlNode, DeepNestingIsNamed) {
  EXPECT_EQ(ErrorOf([] { YamlNode::LoadString("a: " + std::string(20000, '['), "a.yaml"); }),
            "a.yaml: cannot be read as YAML: nested too deeply (yaml-cpp: bad file)");
}

TEST(YamlNode, BoundedNumbersNameTheBoundUnitAndShortValue) {
  const YamlNode root = YamlNode::LoadString(
      "r: 1e39\nn: .nan\ns: abc\nk: 3\nlong: 1" + std::string(308, '0') + "\n", "b.yaml");
  const Bound b{0.01, 1000.0, "m"};
  EXPECT_EQ(ErrorOf([&] { root.Bounded("r", b); }), "b.yaml: r: expected 0.01..1000 m, got 1e+39");
  EXPECT_EQ(ErrorOf([&] { root.Bounded("n", b); }), "b.yaml: n: expected 0.01..1000 m, got nan");
  EXPECT_EQ(ErrorOf([&] { root.Bounded("s", b); }),
            "b.yaml: s: expected a number in 0.01..1000 m, got abc");
  EXPECT_EQ(ErrorOf([&] { root.Child("long").AsString(); }), "(no error)");
  EXPECT_EQ(root.Child("long").Describe(), "1e+308");
  EXPECT_DOUBLE_EQ(root.Bounded("k", b), 3.0);
  EXPECT_DOUBLE_EQ(root.BoundedOr("missing", b, 7.0), 7.0);
}

TEST(Bounds, FlagValuesAreParsedWithinTheirBound) {
  double v = 0.0;
  std::string error;
  EXPECT_FALSE(ParseBounded("1e-300", bounds::kCommandRateHz, &v, &error));
  EXPECT_EQ(error, "expected 0.1..10000 Hz, got '1e-300'");
  EXPECT_FALSE(ParseBounded("inf", bounds::kDurationS, &v, &error));
  EXPECT_FALSE(ParseBounded("5x", bounds::kDurationS, &v, &error));
  EXPECT_FALSE(ParseBounded("", bounds::kDurationS, &v, &error));
  EXPECT_TRUE(ParseBounded("2.5", bounds::kDurationS, &v, &error));
  EXPECT_DOUBLE_EQ(v, 2.5);
  EXPECT_EQ(DescribeBound(bounds::kGearRatio), "0.01..1000 (motor turns per wheel turn)");
  EXPECT_EQ(ShortNumber(1e308), "1e+308");
}

}  // namespace
}  // namespace haul
