// haul-planner-online-bench: OnlineController's tick time in process (no DDS), for a ring of
// N robots (radius 1 m) driving 5 m with the shipped planner settings (20 steps of 8 s,
// paper-table) on a kinematic TeamWorld. Ticks run back to back on simulated 50 Hz time; the
// CPU share at 50 Hz is the mean tick time over the 20 ms period.
//
//   haul-planner-online-bench [--robots N[,N...]] [--seconds S]   (default 4,16 and 60 s)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/planner/online.h"
#include "team_world.h"

namespace {

std::string RingTeam(int n) {
  std::ostringstream yaml;
  yaml << "payload: {mocap_body: payload}\nrobots:\n";
  for (int i = 1; i <= n; ++i) {
    const double a = 2.0 * haul::kPi * (i - 1) / n;
    yaml << "  - {id: " << i << ", mocap_body: robot" << i << ", formation: {x_m: " << std::cos(a)
         << ", y_m: " << std::sin(a) << "}, can: {left_node_id: " << 2 * i - 1
         << ", right_node_id: " << 2 * i << "}}\n";
  }
  yaml << "planner: {goal: [5.0, 0.0, 0.0], system_radius_m: 1.3}\n";
  return yaml.str();
}

double Percentile(std::vector<double> v, double fraction) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(fraction * (v.size() - 1) + 0.5))];
}

void Bench(int robots, double seconds) {
  const haul::TeamConfig config = haul::ParseTeamConfig(RingTeam(robots), "ring.yaml");
  haul::planner::OnlineController controller(config);
  haul::planner::testing::TeamWorld world(config, {});
  haul::planner::OnlineInputs in;
  const int64_t period_ns = 20'000'000;
  int64_t mono = 1'000'000'000, wall = 1'700'000'000'000'000'000;
  std::vector<double> tick_ms, solve_ms;
  for (int i = 0; i * 0.02 < seconds && !controller.done(); ++i) {
    in.mocap = {true, world.Frame(mono), mono};
    for (uint32_t id : world.ids()) in.statuses[id] = {world.Status(id, wall), mono};
    const auto start = std::chrono::steady_clock::now();
    const haul::planner::OnlineOutputs out = controller.Tick({mono, wall}, in);
    tick_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    if (out.status.solve_time_ms > 0) solve_ms.push_back(out.status.solve_time_ms);
    for (const haul::msg::RobotCommand& c : out.commands) world.Apply(c, wall);
    mono += period_ns;
    wall += period_ns;
    world.Step(0.02, wall);
  }
  double mean = 0.0;
  for (double t : tick_ms) mean += t / static_cast<double>(tick_ms.size());
  const haul::Pose2 p = world.payload_W();
  std::printf(
      "online_bench: %2d robots, %zu ticks (%.0f s at 50 Hz): tick median %.3f ms p99 %.3f ms "
      "max %.3f ms mean %.3f ms -> %.1f %% of one core at 50 Hz; solve median %.3f ms p99 "
      "%.3f ms; payload at (%.2f, %.2f), state %s\n",
      robots, tick_ms.size(), tick_ms.size() * 0.02, Percentile(tick_ms, 0.5),
      Percentile(tick_ms, 0.99), Percentile(tick_ms, 1.0), mean, mean / 20.0 * 100.0,
      solve_ms.empty() ? 0.0 : Percentile(solve_ms, 0.5),
      solve_ms.empty() ? 0.0 : Percentile(solve_ms, 0.99), p.x_m, p.y_m,
      haul::planner::ToString(controller.state()));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{4, 16};
  double seconds = 60.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--robots") {
      sizes.clear();
      std::stringstream list(argv[i + 1]);
      for (std::string n; std::getline(list, n, ',');) sizes.push_back(std::atoi(n.c_str()));
    } else if (flag == "--seconds") {
      seconds = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr, "usage: haul-planner-online-bench [--robots N[,N...]] [--seconds S]\n");
      return 2;
    }
  }
  for (int n : sizes) {
    if (n < 1 || n > 31 || seconds <= 0) {
      std::fprintf(stderr, "haul-planner-online-bench: robots must be 1..31, seconds > 0\n");
      return 2;
    }
    Bench(n, seconds);
  }
  return 0;
}
