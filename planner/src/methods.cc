#include "haul/planner/methods.h"

#include <stdexcept>

#include "haul/planner/mpc.h"

namespace haul::planner {

std::vector<std::string> PlannerMethods() {
  std::vector<std::string> methods = {"fg"};
  for (const std::string& m : MpcMethods()) methods.push_back(m);
  return methods;
}

std::unique_ptr<Planner> MakePlanner(std::string_view method, const FactorGraphOptions& options) {
  if (method == "fg") return std::make_unique<FactorGraphPlanner>(options);
  for (const std::string& m : MpcMethods()) {
    if (method != m) continue;
    MpcOptions mpc = MpcPresetOptions(m, options.problem);
    mpc.max_evaluations = options.solver.max_iterations;
    mpc.time_budget_s = options.solver.time_budget_s;
    return std::make_unique<MpcPlanner>(m, mpc);
  }
  std::string known;
  for (const std::string& name : PlannerMethods()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown method '" + std::string(method) + "' (known: " + known +
                              ")");
}

}  // namespace haul::planner
