#pragma once
// The steps a planning job (plan_job.cpp) and a plan along a given pose path
// (along_job.cpp) share: the options' names in the library's errors, the model's settings,
// the stiffness options, and what follows a plan (reschedules, plan.json, the timing).
// Internal to vam::requests; no planner.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "vam/io/option_notes.hpp"
#include "vam/base/error.hpp"
#include "vam/requests/along.hpp"
#include "vam/requests/values.hpp"

namespace vam::requests::detail {

/// Rethrows `e` (the exception being handled) naming the option of the library field it
/// names ("settings.switch_cost" -> --switch-cost), or as it is.
[[noreturn]] void rethrow_naming_option(const OptionValues& v, const Error& e);

/// Runs `f`; a vam::Error naming a library field is rethrown naming its option.
template <class F>
decltype(auto) naming_options(const OptionValues& v, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        rethrow_naming_option(v, e);
    }
}

/// The mode option `key` (0: any mode).
std::optional<ActuatingMode> end_mode(const OptionValues& v, const char* key);

/// The model a plan is made on: the context's base, then the options' geometry, index,
/// thresholds (their unusual values added to `warnings`), scene, payload and process
/// wrenches, deflection bound, switch cost and modes.
void read_model(const OptionValues& v, const PlanContext& context, PlanningSettings& s,
                std::vector<OptionWarning>& warnings);

/// The process wrench, the deflection bound and the stiffness schedule go together, and
/// need an elastostatics object in the geometry (docs/elastostatics.md).
void stiffness_options(const OptionValues& v, const PlanningSettings& s, bool by_stiffness, bool given_model);

/// io's rule of options with no effect (io::ineffective_plan_options), with the given
/// options of `v` and a positive work budget `iterations`, added to `warnings`.
void warn_ineffective(const OptionValues& v, std::size_t iterations, const io::PlanRun& run,
                      std::vector<OptionWarning>& warnings);

/// The pose path's messages: "pose 3" in a library error is the third pose of `along`,
/// named by its line of `file` (or as along[2] inline).
struct AlongNames {
    const std::vector<Pose>* along = nullptr;
    const std::string* file = nullptr;
    const std::vector<int>* lines = nullptr;
};

/// Runs `plan`; an error naming "pose N" of the given pose path is rethrown naming it as
/// AlongNames says, and any other field as naming_options does.
template <class F>
PlanResult naming_poses(const OptionValues& names, const AlongNames& along, F&& plan) {
    return naming_options(names, [&] {
        try {
            return plan();
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput || e.field().rfind("pose ", 0) != 0 || along.along->empty()) throw;
            const std::size_t index = std::stoul(e.field().substr(5)) - 1;
            if (!along.file->empty())
                throw Error(e.kind(), *along.file + " line " + std::to_string(along.lines->at(index)), e.reason());
            throw Error(e.kind(), names.name("along") + "[" + std::to_string(index) + "]", e.reason());
        }
    });
}

/// What follows a plan, as a job asks for it.
struct FollowUp {
    const PlanningSettings* settings = nullptr;
    std::optional<ActuatingMode> start_mode, goal_mode;
    const TrajectoryOptions* timing = nullptr;
    bool timed = false;
    bool by_time = false;       ///< reschedule by timed duration (not already done by the planner)
    bool by_stiffness = false;  ///< reschedule by the peak deflection
    std::string sample_option = "rate";
};

/// Given out.result: the reschedules asked for (of a solved plan), plan.json with its
/// "schedule", "deflection" and "trajectory", and the trajectory of a solved, timed plan.
void follow_plan(PlanOutcome& out, const FollowUp& f, const OptionValues& names);

}  // namespace vam::requests::detail
