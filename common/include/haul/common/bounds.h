#pragma once
// The physical bounds of every number a haul file or flag can give, in one table: the team file
// (common/src/team_config.cc), the scenarios (sim/src/scenario.cc, sim/src/plant_scenario.cc),
// the drill files (bench/src/drill_spec.cc) and the processes' flags read their limits here.
// A value outside its bound (and NaN or inf) is refused at load with the key or flag, the bound
// with its unit and the value in short form:
//   team.yaml: robots[0].gear_ratio: expected 0.01..1000 (motor turns per wheel turn), got 1e+39
//
// The bounds are wide (what a lab's robot, room or run could plausibly need) and exist so that
// nothing downstream overflows, hangs or puts a non-finite number on a bus; the finer checks
// between keys stay in each loader's Validate().

#include <string>

namespace haul {

// A closed range [min, max] and the unit the number is in ("m", "s", "Hz", ...; may be a
// phrase such as "robots" or "motor turns per wheel turn", or empty for a plain number).
struct Bound {
  double min = 0.0;
  double max = 0.0;
  const char* unit = "";
};

// "1e+39", "0.033", "65535": at most 6 significant digits, never hundreds of them.
std::string ShortNumber(double value);

// True when `value` is finite and within `bound`.
bool InBound(double value, const Bound& bound);

// "0.01..1000 m" (or "0.01..1000 (motor turns per wheel turn)" when the unit is a phrase).
std::string DescribeBound(const Bound& bound);

// Empty when `value` is within `bound`; else "expected 0.01..1000 m, got 1e+39".
std::string BoundError(double value, const Bound& bound);

// A flag's value as a number within `bound`: the whole text must be a number. False, with
// `error` set to "expected 0.1..10000 Hz, got '1e-300'", otherwise.
bool ParseBounded(const std::string& text, const Bound& bound, double* value, std::string* error);

namespace bounds {

// ---- lengths and positions ----
inline constexpr Bound kWheelRadiusM{0.001, 1.0, "m"};
inline constexpr Bound kWheelSeparationM{0.01, 10.0, "m"};
inline constexpr Bound kPositionM{-1000.0, 1000.0, "m"};  // world coordinates, goals, starts
inline constexpr Bound kOffsetM{-100.0, 100.0, "m"};      // formation offsets, pushes
inline constexpr Bound kRadiusM{0.0, 100.0, "m"};         // obstacles, system, robot radii
inline constexpr Bound kToleranceM{1e-6, 100.0, "m"};
inline constexpr Bound kMarginM{0.0, 100.0, "m"};
inline constexpr Bound kHeightM{-100.0, 100.0, "m"};
inline constexpr Bound kAngleRad{-1000.0, 1000.0, "rad"};  // yaws (wrapped after reading)
inline constexpr Bound kHeadingToleranceRad{1e-6, 1.5, "rad"};
inline constexpr Bound kSystemRadiusM{0.001, 100.0, "m"};

// ---- the drive ----
inline constexpr Bound kGearRatio{0.01, 1000.0, "motor turns per wheel turn"};
inline constexpr Bound kWheelSpeedRadps{0.01, 1000.0, "rad/s"};
// At the motor (max_wheel_speed_radps * gear_ratio / 2 pi): no Set_Input_Vel is ever beyond it.
inline constexpr Bound kMotorSpeedRevS{0.0, 2000.0, "rev/s"};
inline constexpr Bound kLinearSpeedMps{0.001, 20.0, "m/s"};
inline constexpr Bound kAngularSpeedRadps{0.001, 100.0, "rad/s"};
inline constexpr Bound kWheelAccelRadps2{0.01, 100000.0, "rad/s^2"};
inline constexpr Bound kVelRampRevS2{0.0, 100000.0, "rev/s^2"};
inline constexpr Bound kGainPerS{0.0, 100.0, "1/s"};

// ---- rates and times ----
inline constexpr Bound kAgentRateHz{10.0, 1000.0, "Hz"};
inline constexpr Bound kPlannerRateHz{0.1, 1000.0, "Hz"};
inline constexpr Bound kMocapRateHz{1.0, 1000.0, "Hz"};
inline constexpr Bound kTimeoutS{0.001, 3600.0, "s"};  // watchdogs, stale-data timeouts
inline constexpr Bound kShortTimeS{0.0, 60.0, "s"};    // ramps, holds, lags, latencies
inline constexpr Bound kPeriodS{0.0001, 60.0, "s"};    // cyclic frames, keep-alives
inline constexpr Bound kStepTimeS{0.001, 3600.0, "s"};
inline constexpr Bound kEventTimeS{0.0, 86400.0, "s"};  // when an event or process action happens
inline constexpr Bound kDurationS{0.001, 86400.0, "s"};
inline constexpr Bound kSimDtS{1e-4, 1.0, "s"};
inline constexpr Bound kLatencyS{0.0, 1.0, "s"};  // a mocap system's delay
inline constexpr Bound kLoopTickS{1e-4, 3600.0, "s"};
inline constexpr Bound kSolverBudgetS{1e-6, 3600.0, "s"};
inline constexpr Bound kRecordedTimeS{-9e9, 9e9, "s"};  // time stamps in a recording (ns fit int64)
inline constexpr Bound kFloodRateHz{0.1, 100000.0, "Hz"};
inline constexpr Bound kFloodErrorEvery{0.0, 1000000.0, ""};
inline constexpr Bound kCommandRateHz{0.1, 10000.0, "Hz"};  // a command writer's rate
inline constexpr Bound kStuckHandshakeS{0.0, 60.0, "s"};  // 0: off (dds.security)

// ---- noise and solver numbers ----
inline constexpr Bound kSigma{1e-9, 1e6, ""};  // factor-graph noise sigmas
inline constexpr Bound kSolverTolerance{1e-30, 1.0, ""};
inline constexpr Bound kTuningValue{1e-12, 1e12, ""};  // a sweep's sigmas, weights, tolerances
inline constexpr Bound kSolveTimeMs{1e-6, 3.6e6, "ms"};
inline constexpr Bound kNoiseM{0.0, 10.0, "m"};
inline constexpr Bound kNoiseRad{0.0, 10.0, "rad"};
inline constexpr Bound kNoiseRadps{0.0, 100.0, "rad/s"};
inline constexpr Bound kWheelAtRestRadps{1e-6, 100.0, "rad/s"};

// ---- ids and addresses ----
inline constexpr Bound kDomainId{0.0, 232.0, ""};  // DDS domain ids RTPS can map to ports
inline constexpr Bound kUdpPort{1.0, 65535.0, ""};
inline constexpr Bound kCanNodeId{0.0, 63.0, ""};  // ODrive CAN Simple: 6 bits
inline constexpr Bound kSeed{0.0, 9007199254740992.0, ""};  // 2^53: every seed a number can spell

// ---- counts ----
inline constexpr Bound kRobots{1.0, 256.0, "robots"};
inline constexpr Bound kObstacles{0.0, 10000.0, "obstacles"};
inline constexpr Bound kRuns{1.0, 100000.0, "runs"};
inline constexpr Bound kSweepPoints{1.0, 10000.0, "missions per method"};
inline constexpr Bound kThreads{1.0, 256.0, "threads"};
inline constexpr Bound kRobotId{1.0, 65535.0, ""};
inline constexpr Bound kRealtimePriority{0.0, 99.0, "0: normal scheduling, 1..99: SCHED_FIFO"};
inline constexpr Bound kSteps{1.0, 10000.0, "steps"};  // offline: 1000 steps solve in ~4 s
inline constexpr Bound kExtraSteps{0.0, 100000.0, "steps"};
// What an offline mission may cost: replans (steps * time_step_s / loop.tick_s) and simulation
// steps (steps * time_step_s / sim.dt_s). Beyond these a run would not finish in useful time.
inline constexpr Bound kReplans{1.0, 1e6, "replans"};
inline constexpr Bound kSimSteps{1.0, 1e8, "simulation steps"};

}  // namespace bounds
}  // namespace haul
