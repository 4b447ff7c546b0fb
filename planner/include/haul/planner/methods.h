#pragma once
// Every planning method by name, for tools that pick one on the command line:
//   fg        MR.CAP's factor graph (FactorGraphPlanner)
//   mpc-c-g   MPC with constraints, NLopt AUGLAG + gradient-based local optimiser
//   mpc-c-gf  MPC with constraints, NLopt COBYLA (gradient-free)
//   mpc-p-g   MPC with penalties, AUGLAG
//   mpc-p-gf  MPC with penalties, COBYLA
// The MPC methods take the paper's Table II weights and tolerances (MpcPresetOptions) over
// the factor graph's problem options (Ts, radii, obstacle activation, reference routing), and
// the factor graph's iteration cap and per-solve time budget, so both run the same task.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haul/planner/planner.h"

namespace haul::planner {

std::vector<std::string> PlannerMethods();

// Throws std::invalid_argument naming the unknown method and the known ones.
std::unique_ptr<Planner> MakePlanner(std::string_view method, const FactorGraphOptions& options);

}  // namespace haul::planner
