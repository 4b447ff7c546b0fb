// haul-planner-online-bench: OnlineController's tick time in process (no DDS), for a ring of
// N robots (radius 1 m) driving 5 m with the shipped planner settings (20 steps of 8 s,
// paper-table) on a kinematic TeamWorld. Ticks run back to back on simulated 50 Hz time; the
// CPU share at 50 Hz is the mean tick time over the 20 ms period.
//
//   haul-planner-online-bench [--robots N[,N...]] [--seconds S]   (default 4,16 and 60 s)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "haul/common/process.h"
#include "haul/common/stats.h"
#include "haul/common/team_config.h"
#include "haul/planner/online.h"
#include "haul/planner/testing/team_world.h"

namespace {

// Robot i has CAN nodes 2i - 1 and 2i; node ids end at 63.
constexpr haul::Bound kRingRobots{1, 31, "robots"};

// "4,16": ring sizes, each a whole number within kRingRobots.
haul::Flags::Reader RingSizes(std::vector<int>* out) {
  return [out](const std::string& v) -> std::string {
    out->clear();
    std::stringstream list(v);
    for (std::string n; std::getline(list, n, ',');) {
      long long robots = 0;
      std::string error;
      if (!haul::ParseWhole(n, kRingRobots, &robots, &error)) return error;
      out->push_back(static_cast<int>(robots));
    }
    if (out->empty()) return "expected N[,N...], got '" + v + "'";
    return "";
  };
}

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
      robots, tick_ms.size(), tick_ms.size() * 0.02, haul::Quantile(tick_ms, 0.5),
      haul::Quantile(tick_ms, 0.99), haul::Quantile(tick_ms, 1.0), mean, mean / 20.0 * 100.0,
      solve_ms.empty() ? 0.0 : haul::Quantile(solve_ms, 0.5),
      solve_ms.empty() ? 0.0 : haul::Quantile(solve_ms, 0.99), p.x_m, p.y_m,
      haul::planner::ToString(controller.state()));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{4, 16};
  double seconds = 60.0;
  haul::Flags flags("haul-planner-online-bench", "[--robots N[,N...]] [--seconds S]");
  flags.Custom("--robots", "N[,N...]", RingSizes(&sizes), "ring sizes, 1..31 robots (default 4,16)")
      .Number("--seconds", "S", &seconds, haul::bounds::kDurationS,
              "simulated time per ring at 50 Hz (default 60)");
  return haul::RunMain(flags, argc, argv, [&](const haul::StopSignal&) {
    for (int n : sizes) Bench(n, seconds);
    return haul::Outcome(haul::kExitOk);
  });
}
