#pragma once
// Hard scenes for the planning methods: a seeded generator of offline missions in named
// families, each a sim::Scenario parsed from the same YAML a user could write (so every scene
// can be written out and run again with `haul-bench run --scenario FILE`).
//
// Every scene: the payload goes from (0, 0, 0) to (7, 0, 0) in N = 20 steps of 8 s (the paper's
// loop, preset paper-table), with its team (below), robots of radius 0.12 m, a 0.25 m safety
// margin, and TurtleBot-like wheels: a first-order lag of 0.1 s and wheel-speed noise of
// 0.05 rad/s per 0.05 s sub-step, seeded by the scene's seed. Obstacles are discs.
//
// Families (the geometry is drawn from the seed, within the ranges given):
//   wall-gap        a wall of discs across the way at x in [2.5, 4.5], from y = -5 to 5, with
//                   one gap at y in [-1.5, 1.5] that is 0.2..0.6 m wider than the team's
//                   safety disc.
//   u-trap          a U of discs open toward the start, its bottom at x in [4.5, 5.5] in front
//                   of the goal, 1.5..2.5 m deep, wide enough inside for the team to enter.
//   corridor-turn   the team in two rows 0.3 m apart across the way (robots spread over 1.5 m,
//                   or 0.3 m apart when more fit); the start is in a room of
//                   discs whose only exit is a corridor 1.5..2.5 m long toward the goal, wider
//                   than the line is deep (plus both safety margins) but narrower than the
//                   line's footprint is wide: the payload can leave only turned by 90 degrees.
//                   These scenes set `footprints: true` (the payload, a bar, has a 0.3 m disc;
//                   the robots' discs say where the team is), so fg can plan the turn; the
//                   MPC baselines, which have no footprint terms, keep the covering bubble.
//   clutter-sparse, clutter-medium, clutter-dense
//                   0.1, 0.2, 0.3 discs per square metre (radius 0.1..0.3 m) in x in [1, 6],
//                   y in [-2.5, 2.5], none within the safety disc (plus 0.3 m) of start or goal.
// Teams: `robots` robots evenly on a ring of radius max(0.4, 0.3 n / (2 pi)) m (corridor-turn:
// the line). The same (family, robots, seed) gives the same scene on every machine.

#include <cstdint>
#include <string>
#include <vector>

#include "haul/sim/scenario.h"

namespace haul::bench {

// The family names, in report order.
const std::vector<std::string>& SceneFamilies();

struct SceneSpec {
  std::string family;
  int robots = 4;  // 2..64
  uint64_t seed = 1;
};

// The scene as scenario YAML (the format of bench/scenarios/README.md). Throws
// std::invalid_argument naming an unknown family (and the known ones) or a bad robot count.
std::string SceneYaml(const SceneSpec& spec);

// SceneYaml parsed by sim::ParseScenario; its name is "FAMILY/rN/sSEED".
sim::Scenario MakeScene(const SceneSpec& spec);

// "FAMILY/rN/sSEED".
std::string SceneName(const SceneSpec& spec);

}  // namespace haul::bench
