#include "haul/common/schema.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "haul/common/team_config.h"

namespace haul {
namespace {

enum class Mode { kSlow, kFast };
constexpr NamedValue<Mode> kModeNames[] = {{Mode::kSlow, "slow"}, {Mode::kFast, "fast"}};

struct Inner {
  double rate_hz = 50.0;
};
struct Outer {
  std::string name = "team";
  int count = 3;
  bool on = false;
  Mode mode = Mode::kFast;
  Inner inner;
  std::vector<Inner> list;
};

Schema<Outer> OuterSchema() {
  Schema<Inner> inner;
  inner.Number("rate_hz", &Inner::rate_hz, {1, 100, "Hz"}, "a rate");
  Schema<Outer> s;
  s.Text("name", &Outer::name, "a name", Need::kRequired)
      .Integer("count", &Outer::count, {1, 10, ""}, "a count")
      .Bool("on", &Outer::on, "a switch")
      .Enum("mode", &Outer::mode, kModeNames, "a mode")
      .Section("inner", &Outer::inner, inner, "a section")
      .List("list", &Outer::list, inner, "a list");
  return s;
}

Outer Read(const std::string& yaml) {
  return OuterSchema().Read(YamlNode::LoadString(yaml, "f.yaml"));
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Read(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Schema, ReadsEveryFieldAndKeepsDefaults) {
  const Outer o = Read("name: x\non: true\nmode: slow\ninner: {rate_hz: 5}\nlist: [{}, {rate_hz: 7}]\n");
  EXPECT_EQ(o.name, "x");
  EXPECT_EQ(o.count, 3);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.mode, Mode::kSlow);
  EXPECT_DOUBLE_EQ(o.inner.rate_hz, 5);
  ASSERT_EQ(o.list.size(), 2u);
  EXPECT_DOUBLE_EQ(o.list[0].rate_hz, 50);
  EXPECT_DOUBLE_EQ(o.list[1].rate_hz, 7);
}

TEST(Schema, ErrorsNameFileKeyAndValue) {
  EXPECT_EQ(ErrorOf("count: 2\n"), "f.yaml: name: missing required key");
  EXPECT_EQ(ErrorOf("name: x\ncolor: red\n"),
            "f.yaml: color: unknown key (allowed here: name, count, on, mode, inner, list)");
  EXPECT_EQ(ErrorOf("name: x\ncount: 11\n"), "f.yaml: count: expected 1..10, got 11");
  EXPECT_EQ(ErrorOf("name: x\nmode: medium\n"),
            "f.yaml: mode: expected one of slow, fast, got medium");
  EXPECT_EQ(ErrorOf("name: x\nlist: [{rate_hz: .nan}]\n"),
            "f.yaml: list[0].rate_hz: expected 1..100 Hz, got nan");
  EXPECT_EQ(ErrorOf("name: x\ninner: {rate: 5}\n"),
            "f.yaml: inner.rate: unknown key (allowed here: rate_hz)");
}

TEST(Schema, ChecksTheBoundsOfAConfigMadeInCode) {
  Outer o;
  EXPECT_EQ(OuterSchema().CheckBounds(o), "");
  o.list.resize(2);
  o.list[1].rate_hz = 1e39;
  EXPECT_EQ(OuterSchema().CheckBounds(o), "list[1].rate_hz: expected 1..100 Hz, got 1e+39");
  o.list.clear();
  o.inner.rate_hz = 0;
  EXPECT_EQ(OuterSchema().CheckBounds(o), "inner.rate_hz: expected 1..100 Hz, got 0");
}

TEST(Schema, DocumentsEveryKeyWithItsDefault) {
  const std::vector<FieldDoc> rows = OuterSchema().Document();
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0].key, "name");
  EXPECT_EQ(rows[0].fallback, "required");
  EXPECT_EQ(rows[1].range, "1..10");
  EXPECT_EQ(rows[1].fallback, "3");
  EXPECT_EQ(rows[3].range, "slow, fast");
  EXPECT_EQ(rows[3].fallback, "fast");
  EXPECT_EQ(rows[5].key, "inner.rate_hz");
  EXPECT_EQ(rows[7].key, "list[].rate_hz");
  EXPECT_NE(MarkdownTable(rows).find("| `inner.rate_hz` | number | 1..100 Hz | `50` | a rate |"),
            std::string::npos);
}

TEST(Schema, TheTeamFileIsDocumentedKeyByKey) {
  const std::vector<FieldDoc> rows = TeamConfigFields();
  auto find = [&rows](const std::string& key) {
    for (const FieldDoc& r : rows) {
      if (r.key == key) return r;
    }
    return FieldDoc{};
  };
  EXPECT_EQ(find("robots[].gear_ratio").range, "0.01..1000 (motor turns per wheel turn)");
  EXPECT_EQ(find("robots[].agent.control_rate_hz").fallback, "50");
  EXPECT_EQ(find("planner.on_robot_loss").range, "stop, replan, wait");
  EXPECT_EQ(find("planner.goal").fallback, "required");
}

}  // namespace
}  // namespace haul
