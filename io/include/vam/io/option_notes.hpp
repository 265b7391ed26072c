#pragma once
// The warnings every front end gives about its options (docs/conventions.md section 6):
// an option that has no effect in the run, a threshold that validates but makes little
// sense. One rule, two spellings: the vam program prints each line after
// "vam: warning: ", the Python module raises it with warnings.warn.

#include <string>
#include <vector>

#include "vam/kinematics/indices.hpp"

namespace vam::io {

/// Who names the options: the vam program ("--max-joint-jerk", "--max-psi 74.48") or
/// the Python module ("max_joint_jerk", "max_psi=74.48").
enum class Spelling { Cli, Python };

/// The options of a plan that some runs ignore, and those that decide which.
enum class PlanOption {
    Planner, Time, Iterations, Seed, MaxMemory, Objective,  // the planner's budget and choice
    Rate, Dt, Blend, MaxJointJerk, MaxJointVelocity, MaxJointAcceleration, SwitchDuration,  // the timing
    Along,  // a given pose path: scheduled, not planned
    Timed,  // what times the path: --trajectory or --animate; trajectory=
    SwitchCost, Schedule,  // what the length objective weighs, and the mode choice
};

/// `option` as `spelling` names it ("--max-memory" / "max_memory").
std::string option_name(PlanOption option, Spelling spelling);

/// What decides which options take effect.
struct PlanRun {
    bool along = false;    ///< a given pose path is scheduled, not planned
    bool roadmap = false;  ///< a prepared roadmap is the planner (its budget is its own)
    bool timed = false;    ///< the path is timed (a trajectory is made)
    bool by_time = false;  ///< modes are chosen by timed duration (--schedule time)
    bool duration = false; ///< the objective is the timed duration (--objective duration)
};

/// One warning per kind for the options in `given` that have no effect in `run`: the
/// planner's options with a given pose path, the timing options without a timed path
/// (but for --schedule time and the duration objective, which time every candidate), the
/// time limit beside a work budget, the switch cost and the schedule under the duration
/// objective (its cost is seconds, and it tries both schedules).
std::vector<std::string> ineffective_plan_options(const std::vector<PlanOption>& given, const PlanRun& run,
                                                  Spelling spelling);

/// "a", "a and b", "a, b and c": names (flags, files) in a sentence.
std::string listed(const std::vector<std::string>& names);

/// Warnings for thresholds that validate but make little sense: a maximum psi that
/// looks like radians (pi/2 or less: every pose would be invalid) or leaves few valid
/// poses (below 5 degrees).
std::vector<std::string> unusual_thresholds(const Thresholds& thresholds, Spelling spelling);

}  // namespace vam::io
