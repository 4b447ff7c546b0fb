#pragma once
// haul-bench scenes: every planning method on the hard scenes (scenes.h), offline, interleaved
// scene by scene, with the priors' reference either going around the obstacles (ours) or the
// paper's straight line.
//
//   haul-bench scenes [--families LIST] [--robots LIST] [--seeds N] [--first-seed S]
//                     [--methods LIST] [--references LIST] [--json OUT] [--svg-dir DIR]
//                     [--write-scenes DIR] [--quiet]

#include <iosfwd>
#include <string>
#include <vector>

namespace haul::bench {

int Scenes(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
std::string ScenesUsage();

}  // namespace haul::bench
