#include "launch.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "flags.h"
#include "haul/common/process.h"
#include "haul/common/stats.h"
#include "haul/common/yaml_config.h"
#include "haul/idl/topics.h"
#include "haul/planner/problem.h"
#include "haul/sim/metrics.h"
#include "json_writer.h"
#include "map_svg.h"

namespace haul::bench {
namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
void OnStopSignal(int) { g_stop_requested = 1; }

using SteadyClock = std::chrono::steady_clock;

// ---- processes -------------------------------------------------------------------------

struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int exit_code = -1;   // when it exited normally
  int term_signal = 0;  // when a signal ended it
  bool stop_sent = false;
  bool killed = false;  // needed SIGKILL
  std::vector<std::string> argv;
  std::string log_path;
  int instance = 1;                 // 2, 3, ... for restarts
  bool killed_by_schedule = false;  // a ScheduledAction's SIGKILL
  std::string Describe() const {
    if (running) return "running";
    if (killed_by_schedule) return "killed by the schedule (SIGKILL)";
    if (term_signal != 0) {
      return std::string("ended by signal ") + strsignal(term_signal) +
             (killed ? " (did not stop in time)" : "");
    }
    return "exit " + std::to_string(exit_code);
  }
  // A crash: ended on its own by a signal, or ended with an error before it was told to stop,
  // or would not stop when told.
  bool Crashed() const {
    if (killed_by_schedule) return false;
    if (killed) return true;
    if (term_signal != 0) return !(stop_sent && (term_signal == SIGTERM || term_signal == SIGINT));
    return false;
  }
};

// Owns the child processes: each in its own process group, its output in a log file, and
// killed by the kernel if the launcher dies (PR_SET_PDEATHSIG).
class ProcessGroup {
 public:
  ~ProcessGroup() { StopAll(2.0); }

  void Start(const std::string& name, const std::vector<std::string>& argv,
             const std::string& log_path, bool append = false) {
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("haul-launch: fork failed for " + name);
    if (pid == 0) {
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);
      const int fd =
          open(log_path.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
      const int null_fd = open("/dev/null", O_RDONLY);
      if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    setpgid(pid, pid);
    Child c;
    c.name = name;
    c.pid = pid;
    c.running = true;
    c.argv = argv;
    c.log_path = log_path;
    for (const Child& earlier : children_) c.instance += earlier.name == name ? 1 : 0;
    children_.push_back(c);
  }

  // SIGKILL to the running instance of `name` (its whole group), as a crash would end it.
  // False when it is not running.
  bool Kill(const std::string& name) {
    Child* c = Latest(name);
    if (c == nullptr || !c->running) return false;
    c->killed_by_schedule = true;
    kill(-c->pid, SIGKILL);
    int status = 0;
    waitpid(c->pid, &status, 0);
    c->running = false;
    c->term_signal = SIGKILL;
    return true;
  }

  // Starts `name` again with its arguments, its log appended to (as systemd's Restart= would).
  // False when it was never started or is still running.
  bool Restart(const std::string& name) {
    const Child* c = Latest(name);
    if (c == nullptr || c->running) return false;
    const std::vector<std::string> argv = c->argv;
    const std::string log = c->log_path;
    if (std::FILE* f = std::fopen(log.c_str(), "a")) {
      std::fprintf(f, "---- haul-launch: %s restarted ----\n", name.c_str());
      std::fclose(f);
    }
    Start(name, argv, log, /*append=*/true);
    return true;
  }

  // Reaps whatever has exited; returns the names of children that ended since the last call.
  std::vector<std::string> Reap() {
    std::vector<std::string> ended;
    for (Child& c : children_) {
      if (!c.running) continue;
      int status = 0;
      if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.running = false;
        if (WIFEXITED(status)) c.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) c.term_signal = WTERMSIG(status);
        ended.push_back(c.name);
      }
    }
    return ended;
  }

  // SIGTERM to the named children (their whole groups), then SIGKILL after `grace_s`.
  void Stop(const std::vector<std::string>& names, double grace_s) {
    for (Child& c : children_) {
      if (!c.running || std::find(names.begin(), names.end(), c.name) == names.end()) continue;
      c.stop_sent = true;
      kill(-c.pid, SIGTERM);
    }
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(grace_s);
    while (SteadyClock::now() < deadline && AnyRunning(names)) {
      Reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (Child& c : children_) {
      if (!c.running || std::find(names.begin(), names.end(), c.name) == names.end()) continue;
      c.killed = true;
      kill(-c.pid, SIGKILL);
      int status = 0;
      waitpid(c.pid, &status, 0);
      c.running = false;
      c.term_signal = SIGKILL;
    }
    for (Child& c : children_) {  // stragglers left in a stopped child's group
      if (std::find(names.begin(), names.end(), c.name) != names.end()) kill(-c.pid, SIGKILL);
    }
  }

  void StopAll(double grace_s) {
    std::vector<std::string> names;
    for (const Child& c : children_) names.push_back(c.name);
    Stop(names, grace_s);
  }

  bool AnyRunning(const std::vector<std::string>& names) const {
    for (const Child& c : children_) {
      if (c.running && std::find(names.begin(), names.end(), c.name) != names.end()) return true;
    }
    return false;
  }

  // The latest instance of `name`.
  const Child* Find(const std::string& name) const {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      if (it->name == name) return &*it;
    }
    return nullptr;
  }
  Child* Latest(const std::string& name) { return const_cast<Child*>(Find(name)); }
  const std::vector<Child>& children() const { return children_; }

 private:
  std::vector<Child> children_;
};

// ---- options -------------------------------------------------------------------------

using Options = TeamRun;

std::string ExeDir() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

bool Executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

// --bin-dir alone when given; else the build tree next to this binary, then next to it
// (installed), then PATH.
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
      .Texts("--planner-arg", "ARG", &o->planner_args, "pass ARG to haul-planner (repeatable)");
  return flags;
}

// ---- plan status ---------------------------------------------------------------------

struct PlanLog {
  std::mutex mutex;
  std::vector<double> solve_ms;
  std::vector<double> tick_ms;
  std::string last_detail;
  uint32_t total_steps = 0;
};

}  // namespace

// ---- ground truth and metrics ----------------------------------------------------------

std::vector<TruthSample> LoadTruth(const std::string& path, const TeamConfig& team) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the ground-truth file");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty ground-truth file");
  std::unordered_map<std::string, size_t> column;
  {
    std::stringstream header(line);
    size_t i = 0;
    for (std::string name; std::getline(header, name, ',');) column[name] = i++;
  }
  auto index = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    return it->second;
  };
  const size_t t = index("t_s"), px = index("payload_x_m"), py = index("payload_y_m"),
               pyaw = index("payload_yaw_rad");
  std::vector<std::array<size_t, 3>> robot_columns;
  std::vector<std::array<size_t, 2>> wheel_columns;  // empty without wheel columns
  bool wheels = true;
  for (const RobotConfig& r : team.robots) {
    const std::string p = "r" + std::to_string(r.id) + "_";
    robot_columns.push_back({index(p + "x_m"), index(p + "y_m"), index(p + "yaw_rad")});
    wheels = wheels && column.count(p + "left_radps") && column.count(p + "right_radps");
    if (wheels) wheel_columns.push_back({index(p + "left_radps"), index(p + "right_radps")});
  }
  if (!wheels) wheel_columns.clear();
  std::vector<TruthSample> samples;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      char* end = nullptr;
      v.push_back(std::strtod(f.c_str(), &end));
      if (f.empty() || *end != '\0' || !std::isfinite(v.back())) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ", column " +
                                 std::to_string(v.size()) + ": expected a number, got '" + f + "'");
      }
    }
    if (v.size() < column.size()) continue;  // a last line cut short by the stop
    TruthSample s{v[t], {v[px], v[py], v[pyaw]}, {}};
    for (const auto& c : robot_columns) s.robots_W.push_back({v[c[0]], v[c[1]], v[c[2]]});
    for (const auto& c : wheel_columns) s.wheels_radps.emplace_back(v[c[0]], v[c[1]]);
    samples.push_back(s);
  }
  if (samples.empty()) throw std::runtime_error(path + ": no samples");
  return samples;
}

RunMetrics ComputeRunMetrics(const TeamConfig& team, const std::vector<TruthSample>& truth) {
  RunMetrics m;
  const Vec2 goal = Position(team.planner.goal);
  const Vec2 start = Position(truth.front().payload_W);
  std::vector<Pose2> path;
  double deviation_sum = 0.0;
  for (size_t k = 0; k < truth.size(); ++k) {
    path.push_back(truth[k].payload_W);
    deviation_sum += planner::SegmentDistance(start, goal, Position(truth[k].payload_W));
    if (k > 0)
      m.path_length_m += Distance(Position(truth[k].payload_W), Position(truth[k - 1].payload_W));
  }
  m.avg_deviation_m = deviation_sum / static_cast<double>(truth.size());
  m.distance_to_goal_m = Distance(Position(truth.back().payload_W), goal);
  m.reached_goal = m.distance_to_goal_m <= team.planner.goal_tolerance_m;
  m.duration_s = truth.back().t_s - truth.front().t_s;
  std::vector<planner::Obstacle> obstacles;
  for (const Obstacle& o : team.obstacles) obstacles.push_back({{o.x_m, o.y_m}, o.radius_m});
  m.min_clearance_m = sim::MinClearance(path, obstacles, team.planner.system_radius_m);
  m.collision_free = obstacles.empty() || m.min_clearance_m >= 0.0;
  const size_t n = truth.front().robots_W.size();
  double error_sum = 0.0;
  size_t error_count = 0;
  for (const TruthSample& s : truth) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        const double d0 =
            Distance(Position(truth.front().robots_W[i]), Position(truth.front().robots_W[j]));
        const double e = std::abs(Distance(Position(s.robots_W[i]), Position(s.robots_W[j])) - d0);
        m.max_inter_robot_error_m = std::max(m.max_inter_robot_error_m, e);
        error_sum += e;
        ++error_count;
      }
    }
  }
  if (error_count > 0) m.mean_inter_robot_error_m = error_sum / static_cast<double>(error_count);
  return m;
}

namespace {

// frame_number -> wall ns, the first time each frame appears in a trace file.
std::map<uint64_t, int64_t> ReadTrace(const std::string& path) {
  std::map<uint64_t, int64_t> trace;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    unsigned long long frame = 0;
    long long ns = 0;
    if (std::sscanf(line.c_str(), "%llu,%lld", &frame, &ns) == 2) trace.emplace(frame, ns);
  }
  return trace;
}

}  // namespace

std::vector<double> EndToEndLatenciesMs(const std::string& mocap_trace,
                                        const std::vector<std::string>& agent_traces) {
  const std::map<uint64_t, int64_t> sent = ReadTrace(mocap_trace);
  std::vector<double> latencies;
  for (const std::string& path : agent_traces) {
    for (const auto& [frame, written_ns] : ReadTrace(path)) {
      const auto it = sent.find(frame);
      if (it != sent.end() && written_ns >= it->second) {
        latencies.push_back(static_cast<double>(written_ns - it->second) * 1e-6);
      }
    }
  }
  return latencies;
}

namespace {

void WriteStats(JsonWriter* w, const char* key, const std::vector<double>& v) {
  const sim::TimeStats t = sim::Summarize(v);
  w->Key(key).BeginObject().Key("median").Number(v.empty() ? NAN : t.median_ms);
  w->Key("p90").Number(v.empty() ? NAN : t.p90_ms).Key("p99").Number(Quantile(v, 0.99));
  w->Key("max").Number(v.empty() ? NAN : t.max_ms).Key("total").Number(t.total_ms).EndObject();
}

struct RunOutcome {
  std::string scenario;
  std::string bus;
  RunMetrics metrics;
  std::vector<TruthSample> truth;
  std::vector<double> solve_ms, tick_ms, e2e_ms;
  int planner_exit = -1;
  bool any_crashed = false;
  std::vector<Child> processes;
};

std::string MetricsJson(const TeamConfig& team, const RunOutcome& r) {
  const RunMetrics& m = r.metrics;
  JsonWriter w;
  w.BeginObject().Key("scenario").String(r.scenario).Key("method").String("fg");
  w.Key("robots").Integer(static_cast<long long>(team.robots.size()));
  w.Key("obstacles").Integer(static_cast<long long>(team.obstacles.size()));
  w.Key("steps").Integer(team.planner.steps).Key("reached_goal").Bool(m.reached_goal);
  w.Key("distance_to_goal_m").Number(m.distance_to_goal_m);
  w.Key("avg_deviation_m").Number(m.avg_deviation_m);
  w.Key("max_inter_robot_error_m").Number(m.max_inter_robot_error_m);
  w.Key("mean_inter_robot_error_m").Number(m.mean_inter_robot_error_m);
  w.Key("path_length_m").Number(m.path_length_m).Key("min_clearance_m").Number(m.min_clearance_m);
  w.Key("collision_free").Bool(m.collision_free);
  w.Key("solves").Integer(static_cast<long long>(r.solve_ms.size()));
  WriteStats(&w, "solve_time_ms", r.solve_ms);
  WriteStats(&w, "tick_time_ms", r.tick_ms);
  WriteStats(&w, "e2e_latency_ms", r.e2e_ms);
  w.Key("e2e_samples").Integer(static_cast<long long>(r.e2e_ms.size()));
  w.Key("duration_s").Number(m.duration_s).Key("bus").String(r.bus);
  w.Key("planner_exit_code").Integer(r.planner_exit).Key("any_process_crashed").Bool(r.any_crashed);
  w.Key("processes").BeginArray();
  for (const Child& c : r.processes) {
    w.BeginObject().Key("name").String(c.name).Key("outcome").String(c.Describe());
    w.Key("instance").Integer(c.instance).Key("crashed").Bool(c.Crashed()).EndObject();
  }
  w.EndArray().Key("path").BeginArray();
  for (size_t k = 0; k < r.truth.size(); k += 5) {  // every 5th sample (10 Hz at 50 Hz truth)
    const Pose2& X = r.truth[k].payload_W;
    w.BeginArray().Number(X.x_m).Number(X.y_m).Number(X.yaw_rad).EndArray();
  }
  w.EndArray().EndObject();
  return w.str() + "\n";
}

std::string PathsSvg(const TeamConfig& team, const RunOutcome& r) {
  static const char* kColors[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd",
                                  "#8c564b", "#e377c2", "#17becf", "#7f7f7f"};
  MapSpec spec;
  spec.title = "haul run " + r.scenario + ": payload and robots";
  MapPath payload{"payload", {}, "#d62728", 2.5, true};
  std::vector<MapPath> robots;
  for (size_t i = 0; i < team.robots.size(); ++i) {
    robots.push_back(
        {"robot " + std::to_string(team.robots[i].id), {}, kColors[i % 8], 1.0, i < 8});
  }
  for (const TruthSample& s : r.truth) {
    payload.points.push_back(Position(s.payload_W));
    for (size_t i = 0; i < robots.size(); ++i) robots[i].points.push_back(Position(s.robots_W[i]));
  }
  for (const MapPath& p : robots) spec.paths.push_back(p);
  spec.paths.push_back(payload);
  const double bubble = team.planner.system_radius_m;
  for (const Obstacle& o : team.obstacles) {
    spec.circles.push_back({{o.x_m, o.y_m}, o.radius_m + bubble, "none", "#999999", true});
    spec.circles.push_back({{o.x_m, o.y_m}, o.radius_m, "#444444", "#444444", false});
  }
  spec.markers.push_back({"start", Position(r.truth.front().payload_W), "#d62728"});
  spec.markers.push_back({"goal", Position(team.planner.goal), "#000000"});
  return RenderMapSvg(spec);
}

std::string SummaryTable(const RunOutcome& r) {
  const RunMetrics& m = r.metrics;
  char b[2048];
  std::snprintf(b, sizeof(b),
                "run %s on %s\n"
                "  reached goal                %s\n"
                "  distance to goal (m)        %.4f\n"
                "  avg deviation (m)           %.4f\n"
                "  max inter-robot error (m)   %.4f\n"
                "  path length (m)             %.3f\n"
                "  min clearance (m)           %.3f\n"
                "  collision free              %s\n"
                "  duration (s)                %.1f\n"
                "  solve ms median / p99       %.4f / %.4f (%zu solves)\n"
                "  e2e latency ms median / p99 %.3f / %.3f (%zu samples)\n"
                "  planner exit                %d\n",
                r.scenario.c_str(), r.bus.c_str(), m.reached_goal ? "yes" : "no",
                m.distance_to_goal_m, m.avg_deviation_m, m.max_inter_robot_error_m, m.path_length_m,
                m.min_clearance_m, m.collision_free ? "yes" : "no", m.duration_s,
                Quantile(r.solve_ms, 0.5), Quantile(r.solve_ms, 0.99), r.solve_ms.size(),
                Quantile(r.e2e_ms, 0.5), Quantile(r.e2e_ms, 0.99), r.e2e_ms.size(),
                r.planner_exit);
  std::string t = b;
  for (const Child& c : r.processes) {
    t += "  process " + c.name + ": " + c.Describe() + (c.Crashed() ? "  CRASHED" : "") + "\n";
  }
  return t;
}

std::string Stem(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') + 1);
  return base.substr(0, base.find('.'));
}

}  // namespace

std::string LaunchUsage() {
  Options o;
  return LaunchFlags(&o)
      .Footer("\nRuns the simulated team through the real processes (haul-sim, one haul-agent per\n"
              "robot, haul-mocap-bridge, haul-planner), waits for the planner to end the mission,\n"
              "stops everything and writes DIR/metrics.json, DIR/paths.svg and DIR/logs/. The last\n"
              "line is \"report: DIR\". A robot with interface ros2 gets haul-ros2-base (its ROS 2\n"
              "base driver, on Cyclone DDS) instead of a haul-agent.\n\n"
              "Exit status: 0 when the goal was reached and no process crashed, 1 otherwise, 2 on bad\n"
              "arguments or a bad team file.\n")
      .Usage();
}

namespace {

struct Binaries {
  std::string sim, agent, bridge, planner;
  std::string ros2_base;  // only when a robot has interface ros2
};

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The launcher's own record of what it did, for TeamRunResult::timeline.
struct Timeline {
  std::vector<TimelineEntry> entries;
  void Add(const std::string& what) { entries.push_back({WallNs(), what}); }
};

// What drives a robot's motors in the run: its haul-agent, or, for interface ros2, the ROS 2
// base driver haul-ros2-base plays in its place.
bool IsRos2(const RobotConfig& r) { return r.interface == RobotInterface::kRos2; }
std::string RobotProcessName(const RobotConfig& r) {
  return (IsRos2(r) ? "haul-ros2-base-" : "haul-agent-") + std::to_string(r.id);
}
std::vector<std::string> RobotProcessArgs(const Options& o, const RobotConfig& r,
                                          const Binaries& bin, const std::string& bus,
                                          const std::string& logs) {
  const std::string id = std::to_string(r.id);
  if (IsRos2(r)) return {bin.ros2_base, "--config", o.team_file, "--robot", id, "--can", bus};
  return {bin.agent, "--config", o.team_file,
          "--robot", id,         "--can",
          bus,       "--trace",  logs + "/agent_" + id + "_trace.csv"};
}

// The processes that drive the robots' motors, in team order.
std::vector<std::string> AgentNames(const TeamConfig& team) {
  std::vector<std::string> names;
  for (const RobotConfig& r : team.robots) names.push_back(RobotProcessName(r));
  return names;
}

// Starts haul-sim, the agents and the bridge; returns haul-planner's command line, which the
// caller starts (at once, or at planner_start_s).
std::vector<std::string> StartTeam(const Options& o, const TeamConfig& team, const Binaries& bin,
                                   const std::string& bus, const std::string& logs,
                                   ProcessGroup* procs, Timeline* timeline) {
  procs->Start("haul-sim",
               {bin.sim, "--config", o.team_file, "--scenario", o.scenario_file, "--bus", bus,
                "--truth", logs + "/truth.csv", "--events-log", logs + "/events.log",
                "--mocap-trace", logs + "/mocap_trace.csv"},
               logs + "/haul-sim.log");
  timeline->Add("start haul-sim");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // axes and NatNet server up
  for (const RobotConfig& r : team.robots) {
    procs->Start(RobotProcessName(r), RobotProcessArgs(o, r, bin, bus, logs),
                 logs + "/" + RobotProcessName(r) + ".log");
    timeline->Add("start " + RobotProcessName(r));
  }
  procs->Start("haul-mocap-bridge",
               {bin.bridge, "--config", o.team_file, "--source", "natnet:unicast:127.0.0.1"},
               logs + "/haul-mocap-bridge.log");
  timeline->Add("start haul-mocap-bridge");
  std::vector<std::string> planner = {bin.planner, "--config", o.team_file, "--max-duration-s",
                                      std::to_string(static_cast<int>(o.timeout_s))};
  planner.insert(planner.end(), o.planner_args.begin(), o.planner_args.end());
  return planner;
}

// Plays the scheduled actions as they fall due, in order of time. Times are on haul-sim's
// clock (its events log's first line: time 0 on the wall clock), so a kill and a simulator
// event scheduled for the same time happen together however long haul-sim took to start; on
// the launcher's (since it started haul-sim) only if that line does not come within 10 s.
class Schedule {
 public:
  Schedule(const Options& o, std::vector<std::string> planner_argv, const std::string& logs)
      : logs_(logs) {
    actions_ = o.actions;
    extras_ = o.extras;
    extras_.push_back({"haul-planner", std::move(planner_argv)});
    actions_.push_back({ScheduledAction::Kind::kStart, o.planner_start_s, "haul-planner"});
    std::stable_sort(
        actions_.begin(), actions_.end(),
        [](const ScheduledAction& a, const ScheduledAction& b) { return a.at_s < b.at_s; });
  }

  void PlayDue(double launcher_s, ProcessGroup* procs, Timeline* timeline, std::ostream& err) {
    if (sim_start_wall_ns_ == 0) {
      std::ifstream in(logs_ + "/events.log");
      std::string line;
      const std::string key = "0.000 start wall_ns=";
      if (std::getline(in, line) && line.rfind(key, 0) == 0 && line.size() > key.size() + 10) {
        sim_start_wall_ns_ = std::strtoll(line.c_str() + key.size(), nullptr, 10);
      }
    }
    double elapsed_s = launcher_s;
    if (sim_start_wall_ns_ != 0) {
      elapsed_s = static_cast<double>(WallNs() - sim_start_wall_ns_) * 1e-9;
    } else if (launcher_s < 10.0) {
      return;  // haul-sim has not started its clock yet
    }
    while (next_ < actions_.size() && actions_[next_].at_s <= elapsed_s) {
      const ScheduledAction& a = actions_[next_++];
      bool done = false;
      switch (a.kind) {
        case ScheduledAction::Kind::kKill:
          done = procs->Kill(a.process);
          if (done) timeline->Add("kill " + a.process);
          break;
        case ScheduledAction::Kind::kRestart:
          done = procs->Restart(a.process);
          if (done) timeline->Add("restart " + a.process);
          break;
        case ScheduledAction::Kind::kStart:
          for (const ExtraProcess& x : extras_) {
            if (x.name != a.process) continue;
            procs->Start(x.name, x.argv, logs_ + "/" + x.name + ".log");
            timeline->Add("start " + x.name);
            done = true;
          }
          break;
      }
      const char* verb = a.kind == ScheduledAction::Kind::kKill      ? "kill"
                         : a.kind == ScheduledAction::Kind::kRestart ? "restart"
                                                                     : "start";
      err << "haul-launch: t = " << std::fixed << std::setprecision(2) << elapsed_s
          << std::defaultfloat << " s: " << verb << " " << a.process
          << (done ? "" : " (not possible: not running / never started / unknown)") << "\n";
    }
  }

  // True while an action for `name` is still to come (the mission is not over if its planner
  // is to be restarted).
  bool Pending(const std::string& name) const {
    for (size_t k = next_; k < actions_.size(); ++k) {
      if (actions_[k].process == name) return true;
    }
    return false;
  }
  std::vector<std::string> ExtraNames() const {
    std::vector<std::string> names;
    for (const ExtraProcess& x : extras_) {
      if (x.name != "haul-planner") names.push_back(x.name);
    }
    return names;
  }

 private:
  std::string logs_;
  std::vector<ScheduledAction> actions_;
  std::vector<ExtraProcess> extras_;
  size_t next_ = 0;
  int64_t sim_start_wall_ns_ = 0;
};

// Waits for the planner to end the mission, the timeout, a signal, or the plant to die, playing
// the schedule meanwhile.
void WaitForMission(const Options& o, ProcessGroup* procs, PlanLog* plan, Schedule* schedule,
                    Timeline* timeline, SteadyClock::time_point start, std::ostream& err) {
  auto last_progress = start;
  while (!g_stop_requested) {
    const double elapsed = std::chrono::duration<double>(SteadyClock::now() - start).count();
    schedule->PlayDue(elapsed, procs, timeline, err);
    for (const std::string& name : procs->Reap()) {
      err << "haul-launch: " << name << " ended: " << procs->Find(name)->Describe() << "\n";
      timeline->Add("ended " + name + " " + procs->Find(name)->Describe());
    }
    const Child* planner = procs->Find("haul-planner");
    if (planner != nullptr && !planner->running && !schedule->Pending("haul-planner")) return;
    if (!procs->Find("haul-sim")->running) return;
    if (elapsed > o.timeout_s) {
      err << "haul-launch: mission not over after " << o.timeout_s << " s: stopping\n";
      return;
    }
    if (SteadyClock::now() - last_progress > std::chrono::seconds(5)) {
      last_progress = SteadyClock::now();
      std::lock_guard<std::mutex> lock(plan->mutex);
      err << "haul-launch: t = " << static_cast<int>(elapsed) << " s, " << plan->solve_ms.size()
          << " solves, planner: " << plan->last_detail << "\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void StopTeam(const TeamConfig& team, const std::vector<std::string>& extras, ProcessGroup* procs) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // last truth rows
  procs->Stop({"haul-planner"}, 3.0);
  procs->Stop(extras, 3.0);
  procs->Stop(AgentNames(team), 3.0);  // while the controllers still listen to their stop frames
  procs->Stop({"haul-mocap-bridge"}, 3.0);
  procs->Stop({"haul-sim"}, 3.0);
}

}  // namespace

TeamRunResult RunTeam(const TeamRun& o, std::ostream& err) {
  TeamConfig team;
  try {
    team = LoadTeamConfig(o.team_file);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (team.mocap.input != PoseSource::kBridge) {
    throw UsageError(o.team_file +
                     ": mocap.input: haul-sim streams NatNet for haul-mocap-bridge; a run "
                     "needs mocap.input bridge, got " +
                     ToString(team.mocap.input));
  }
  const std::string logs = o.out_dir + "/logs";
  MakeDirs(logs);
  Binaries bin{FindBinary(o, "haul-sim", "sim"), FindBinary(o, "haul-agent", "robot_agent"),
               FindBinary(o, "haul-mocap-bridge", "mocap_bridge"),
               FindBinary(o, "haul-planner", "planner"), ""};
  for (const RobotConfig& rc : team.robots) {
    if (IsRos2(rc)) bin.ros2_base = FindBinary(o, "haul-ros2-base", "sim");
  }
  RunOutcome r;
  r.scenario = Stem(o.scenario_file);
  r.bus = ChooseBus(o.bus);
  err << "haul-launch: " << team.robots.size() << " robots on " << r.bus << ", logs in " << logs
      << "\n";
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  PlanLog plan;
  dds::Participant participant(ParticipantOptionsFor(team, dds::kMonitorRole, "haul-launch"));
  msg::Subscriber<msg::PlanStatus> plan_sub(participant, [&plan](const msg::PlanStatus& s) {
    std::lock_guard<std::mutex> lock(plan.mutex);
    if (s.iterations > 0) plan.solve_ms.push_back(s.solve_time_ms);
    plan.tick_ms.push_back(s.tick_time_ms);
    plan.last_detail =
        "step " + std::to_string(s.step) + "/" + std::to_string(s.total_steps) + ", " +
        std::to_string(s.distance_to_goal_m).substr(0, 5) + " m to go" +
        (s.detail.empty() ? "" : " (" + s.detail.substr(0, s.detail.find(':')) + ")");
  });
  ProcessGroup procs;
  Timeline timeline;
  const auto start = SteadyClock::now();
  Schedule schedule(o, StartTeam(o, team, bin, r.bus, logs, &procs, &timeline), logs);
  WaitForMission(o, &procs, &plan, &schedule, &timeline, start, err);
  StopTeam(team, schedule.ExtraNames(), &procs);
  for (const Child& c : procs.children()) {
    if (c.stop_sent || c.killed) timeline.Add("stopped " + c.name + " " + c.Describe());
  }
  const Child* planner = procs.Find("haul-planner");
  if (planner != nullptr) {
    r.planner_exit = planner->term_signal == 0 ? planner->exit_code : -planner->term_signal;
  }
  r.processes = procs.children();
  for (const Child& c : r.processes) r.any_crashed = r.any_crashed || c.Crashed();
  r.truth = LoadTruth(logs + "/truth.csv", team);
  r.metrics = ComputeRunMetrics(team, r.truth);
  {
    std::lock_guard<std::mutex> lock(plan.mutex);
    r.solve_ms = plan.solve_ms;
    r.tick_ms = plan.tick_ms;
  }
  std::vector<std::string> traces;
  for (const RobotConfig& rc : team.robots) {
    if (!IsRos2(rc)) traces.push_back(logs + "/agent_" + std::to_string(rc.id) + "_trace.csv");
  }
  r.e2e_ms = EndToEndLatenciesMs(logs + "/mocap_trace.csv", traces);
  WriteTextFile("--out", o.out_dir + "/metrics.json", MetricsJson(team, r));
  WriteTextFile("--out", o.out_dir + "/paths.svg", PathsSvg(team, r));
  TeamRunResult result;
  result.bus = r.bus;
  result.metrics = r.metrics;
  result.truth = r.truth;
  result.planner_exit = r.planner_exit;
  result.any_crashed = r.any_crashed;
  for (const Child& c : r.processes) {
    result.processes.push_back(
        {c.name, c.instance, c.Describe(), c.Crashed(), c.killed_by_schedule});
  }
  result.timeline = timeline.entries;
  result.e2e_ms = r.e2e_ms;
  result.summary = SummaryTable(r);
  return result;
}

namespace {

int RunLaunch(const Options& o, std::ostream& out, std::ostream& err) {
  const TeamRunResult r = RunTeam(o, err);
  out << r.summary << "report: " << o.out_dir << "\n";
  return (r.planner_exit == 0 && r.metrics.reached_goal && !r.any_crashed) ? 0 : 1;
}

}  // namespace

int Launch(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Options o;
  Flags flags = LaunchFlags(&o);
  try {
    if (!flags.Parse(args)) {
      out << LaunchUsage();
      return kExitOk;
    }
    return RunLaunch(o, out, err);
  } catch (const UsageError& e) {
    err << "haul-launch: " << e.what() << "\n(see haul-launch --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "haul-launch: " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace haul::bench
