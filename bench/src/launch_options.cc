// haul-launch's options (launch_options.h) and its usage text.
#include "launch_options.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "haul/common/bounds.h"

namespace haul::bench {
namespace internal {
namespace {


bool Executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

std::string CheckBus(const std::string& bus) {
  if (bus == "auto" || !CanonicalCanBus(bus).empty()) return "";
  return "expected auto, socketcan:IFACE or unixbus:NAME, got '" + bus + "'";
}

std::string CheckDirectory(const std::string& dir) {
  struct stat st {};
  if (stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return "";
  return "'" + dir + "' is not a directory";
}

constexpr Bound kLaunchTimeoutS{1e-6, 86400.0, "s"};
constexpr Bound kSimSeed{1.0, 9007199254740992.0, ""};  // 0 is taken: "haul-sim's default"

}  // namespace

std::string ExeDir() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

std::string FindBinary(const Options& o, const std::string& name, const std::string& module) {
  if (!o.bin_dir.empty()) {
    const std::string path = o.bin_dir + "/" + name;
    if (!Executable(path)) throw UsageError("--bin-dir: no executable " + path);
    return path;
  }
  std::vector<std::string> candidates;
  const std::string here = ExeDir();
  candidates.push_back(here + "/../" + module + "/" + name);
  candidates.push_back(here + "/" + name);
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    for (std::string d; std::getline(dirs, d, ':');) candidates.push_back(d + "/" + name);
  }
  for (const std::string& c : candidates) {
    if (Executable(c)) return c;
  }
  throw std::runtime_error("haul-launch: cannot find " + name +
                           " (looked in --bin-dir, the build tree and PATH)");
}

std::string ChooseBus(const std::string& requested) {
  if (requested != "auto") return requested;
  struct stat st {};
  if (stat("/sys/class/net/vcan0", &st) == 0) return "socketcan:vcan0";
  return "unixbus:haul-launch-" + std::to_string(getpid());
}

void MakeDirs(const std::string& dir) {
  std::string partial;
  std::stringstream parts(dir);
  if (!dir.empty() && dir[0] == '/') partial = "/";
  for (std::string p; std::getline(parts, p, '/');) {
    if (p.empty()) continue;
    partial += p + "/";
    mkdir(partial.c_str(), 0755);
  }
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw std::runtime_error("haul-launch: cannot create --out directory '" + dir + "'");
  }
}

Flags LaunchFlags(Options* o) {
  Flags flags("haul-launch", "--config TEAM.yaml --scenario SIM.yaml --out DIR [options]");
  flags.Text("--config", "TEAM.yaml", &o->team_file,
             "team file (robots, CAN node ids, goal, obstacles, DDS domain)").Require()
      .Text("--scenario", "SIM.yaml", &o->scenario_file,
            "haul-sim scenario (start poses, noise, events; sim/scenarios/README.md)").Require()
      .Text("--out", "DIR", &o->out_dir, "report directory (created)").Require()
      .Custom("--bus", "SPEC", [o](const std::string& v) { o->bus = v; return CheckBus(v); },
              "auto (default: socketcan:vcan0 when the host has vcan0, else a userspace\n"
              "unixbus), or any haul::can bus: socketcan:IFACE, unixbus:NAME")
      .Number("--timeout-s", "S", &o->timeout_s, kLaunchTimeoutS,
              "give up (and fail) when the mission has not ended after S s (default 150)")
      .Custom("--bin-dir", "DIR", [o](const std::string& v) { o->bin_dir = v; return CheckDirectory(v); },
              "where the haul binaries are (default: the build tree, then PATH)")
      .Texts("--planner-arg", "ARG", &o->planner_args, "pass ARG to haul-planner (repeatable)")
      .Integer("--sim-seed", "N", &o->sim_seed, kSimSeed,
               "haul-sim --seed N: every random draw of the plant (default: haul-sim's, 1)");
  return flags;
}

}  // namespace internal

std::string LaunchUsage() {
  internal::Options o;
  return internal::LaunchFlags(&o)
      .Footer("\nRuns the simulated team through the real processes (haul-sim, one haul-agent per\n"
              "robot, haul-mocap-bridge, haul-planner), waits for the planner to end the mission,\n"
              "stops everything and writes DIR/metrics.json, DIR/paths.svg and DIR/logs/. The last\n"
              "line is \"report: DIR\". A robot with interface ros2 gets haul-ros2-base (its ROS 2\n"
              "base driver, on Cyclone DDS) instead of a haul-agent.\n\n"
              "Exit status: 0 when the goal was reached and no process crashed, 1 otherwise, 2 on bad\n"
              "arguments or a bad team file.\n")
      .Usage();
}

}  // namespace haul::bench
