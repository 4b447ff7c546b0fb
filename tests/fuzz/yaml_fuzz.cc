// libFuzzer target over the YAML loaders: the team file, the offline scenario, the plant
// scenario and the drill file (built with clang++ -fsanitize=fuzzer,address,undefined by
// tests/fuzz/CMakeLists.txt). The first byte picks the loader, the rest is the file. A loader
// may only accept the file or throw ConfigError naming the file; anything else (another
// exception, a crash, UB, a hang) is a defect. What it accepts must be within the bounds table:
// every loaded team passes Validate again, and its numbers are finite.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "haul/bench/drill.h"
#include "haul/common/team_config.h"
#include "haul/common/yaml_config.h"
#include "haul/sim/plant_scenario.h"
#include "haul/sim/scenario.h"

namespace {

[[noreturn]] void Broken(const std::string& what) {
  std::fprintf(stderr, "yaml_fuzz: broken: %s\n", what.c_str());
  std::abort();
}

// A folder laid out like the source tree, so that a drill's ../../sim/scenarios/... resolve.
std::string DrillDir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/haul_yaml_fuzz_XXXXXX";
    const std::string root = mkdtemp(tmpl);
    const std::string drills = root + "/tests/drills";
    if (std::system(("mkdir -p " + drills).c_str()) != 0 ||
        symlink(HAUL_SOURCE_DIR "/sim", (root + "/sim").c_str()) != 0) {
      Broken("cannot lay out " + root);
    }
    return drills;
  }();
  return dir;
}

const haul::TeamConfig& Team() {
  static const haul::TeamConfig team =
      haul::LoadTeamConfig(HAUL_SOURCE_DIR "/sim/scenarios/exp3_team.yaml");
  return team;
}

void CheckTeam(const haul::TeamConfig& t) {
  haul::Validate(t);  // what the loader accepted passes its own checks again
  for (const haul::RobotConfig& r : t.robots) {
    if (!std::isfinite(r.gear_ratio * r.max_wheel_speed_radps / r.wheel_radius_m)) {
      Broken("a team with non-finite robot numbers was accepted");
    }
  }
  if (!std::isfinite(t.planner.goal.x_m + t.planner.goal.y_m + t.planner.control_rate_hz)) {
    Broken("a team with a non-finite planner number was accepted");
  }
}

void Load(uint8_t which, const std::string& text) {
  switch (which % 4) {
    case 0:
      CheckTeam(haul::ParseTeamConfig(text, "fuzz.yaml"));
      break;
    case 1:
      haul::sim::ParseScenario(text, "fuzz.yaml");
      break;
    case 2:
      haul::sim::ParsePlantScenario(text, "fuzz.yaml", Team());
      break;
    default: {
      const std::string path = DrillDir() + "/fuzz.yaml";
      std::ofstream(path, std::ios::trunc) << text;
      haul::bench::LoadDrill(path);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    Load(data[0], text);
  } catch (const haul::ConfigError& e) {
    // Named: the file itself, or a file it refers to (a drill's team or scenario).
    const std::string what = e.what();
    if (what.find(": ") == std::string::npos || what.find(": ") == 0) {
      Broken(std::string("an error that does not name the file: ") + e.what());
    }
  } catch (const std::exception& e) {
    Broken(std::string("not a ConfigError: ") + e.what());
  }
  return 0;
}
