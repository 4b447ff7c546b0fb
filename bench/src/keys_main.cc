// haul-config-keys: the key tables of haul's config files, printed from their schemas (the same
// tables the loaders read with), as Markdown. The READMEs hold these tables between
// "<!-- keys FILE: begin -->" and "<!-- keys FILE: end -->"; tests/docs/keys_test.sh checks that
// they are what this prints (and --update-readmes SRC rewrites them).
//
//   haul-config-keys team|scenario|plant|drill
//   haul-config-keys --update-readmes SOURCE_DIR

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "haul/bench/drill.h"
#include "haul/common/flags.h"
#include "haul/common/process.h"
#include "haul/common/team_config.h"
#include "haul/sim/plant_scenario.h"
#include "haul/sim/scenario.h"

namespace {

struct KeyTable {
  const char* name;    // what the command line says
  const char* readme;  // where the table lives, below the source folder
};
constexpr KeyTable kTables[] = {{"team", "deploy/config/README.md"},
                                {"scenario", "bench/scenarios/README.md"},
                                {"plant", "sim/scenarios/README.md"},
                                {"drill", "tests/drills/README.md"}};

std::string TableOf(const std::string& name) {
  if (name == "team") return haul::MarkdownTable(haul::TeamConfigFields());
  if (name == "scenario") return haul::MarkdownTable(haul::sim::ScenarioFields());
  if (name == "plant") return haul::MarkdownTable(haul::sim::PlantScenarioFields(haul::TeamConfig{}));
  if (name == "drill") return haul::MarkdownTable(haul::bench::DrillFields());
  throw haul::UsageError("expected team, scenario, plant or drill, got '" + name + "'");
}

// Replaces the text between the file's markers for `name` with the table.
void UpdateReadme(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string begin = "<!-- keys " + name + ": begin -->\n";
  const std::string end = "<!-- keys " + name + ": end -->";
  const size_t a = s.find(begin);
  const size_t b = s.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) {
    throw std::runtime_error(path + ": no '" + begin.substr(0, begin.size() - 1) + "' ... '" + end +
                             "' markers");
  }
  s = s.substr(0, a + begin.size()) + TableOf(name) + s.substr(b);
  std::ofstream out(path);
  out << s;
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::string source;
  haul::Flags flags("haul-config-keys", "team|scenario|plant|drill | --update-readmes SOURCE_DIR");
  flags.Text("--update-readmes", "SOURCE_DIR", &source,
             "rewrite the key tables of the four READMEs under SOURCE_DIR")
      .Operands("FILE", &names)
      .Footer("Prints the key table of one config file (Markdown): the team file, the offline\n"
              "scenario, the plant scenario or the drill file.\n");
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal&) -> haul::Outcome {
    if (!source.empty()) {
      for (const KeyTable& t : kTables) UpdateReadme(source + "/" + t.readme, t.name);
      return haul::kExitOk;
    }
    if (names.size() != 1) throw haul::UsageError("name one file: team, scenario, plant or drill");
    std::cout << TableOf(names[0]);
    return haul::kExitOk;
  });
}
