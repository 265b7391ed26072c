#include "vam/io/option_notes.hpp"

#include <algorithm>
#include <cstdio>
#include <initializer_list>

#include "vam/io/number_format.hpp"

namespace vam::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool has(const std::vector<PlanOption>& given, PlanOption option) {
    return std::find(given.begin(), given.end(), option) != given.end();
}

/// The options of `of` that were given, named, for one warning line.
std::vector<std::string> named(const std::vector<PlanOption>& given, std::initializer_list<PlanOption> of,
                               Spelling spelling) {
    std::vector<std::string> out;
    for (PlanOption option : of)
        if (has(given, option)) out.push_back(option_name(option, spelling));
    return out;
}

std::string have(const std::vector<std::string>& names) { return names.size() == 1 ? " has" : " have"; }

/// "--max-psi 74.48" / "max_psi=74.48".
std::string max_psi_set(const std::string& value, Spelling spelling) {
    return spelling == Spelling::Cli ? "--max-psi " + value : "max_psi=" + value;
}

}  // namespace

std::string option_name(PlanOption option, Spelling spelling) {
    const bool cli = spelling == Spelling::Cli;
    switch (option) {
        case PlanOption::Planner: return cli ? "--planner" : "planner";
        case PlanOption::Time: return cli ? "--time" : "time";
        case PlanOption::Iterations: return cli ? "--iterations" : "iterations";
        case PlanOption::Seed: return cli ? "--seed" : "seed";
        case PlanOption::MaxMemory: return cli ? "--max-memory" : "max_memory";
        case PlanOption::Objective: return cli ? "--objective" : "objective";
        case PlanOption::Rate: return cli ? "--rate" : "rate";
        case PlanOption::Dt: return cli ? "--dt" : "dt";
        case PlanOption::Blend: return cli ? "--blend" : "blend";
        case PlanOption::MaxJointJerk: return cli ? "--max-joint-jerk" : "max_joint_jerk";
        case PlanOption::MaxJointVelocity: return cli ? "--max-joint-velocity" : "max_joint_velocity";
        case PlanOption::MaxJointAcceleration: return cli ? "--max-joint-acceleration" : "max_joint_acceleration";
        case PlanOption::SwitchDuration: return cli ? "--switch-duration" : "switch_duration";
        case PlanOption::Along: return cli ? "--along" : "along";
        case PlanOption::Timed: return cli ? "--trajectory or --animate" : "trajectory";
        case PlanOption::SwitchCost: return cli ? "--switch-cost" : "switch_cost";
        case PlanOption::Schedule: return cli ? "--schedule" : "schedule";
    }
    return "?";
}

std::string listed(const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) text += i + 1 == names.size() ? " and " : ", ";
        text += names[i];
    }
    return text;
}

std::vector<std::string> ineffective_plan_options(const std::vector<PlanOption>& given, const PlanRun& run,
                                                  Spelling spelling) {
    using O = PlanOption;
    const auto name = [spelling](PlanOption option) { return option_name(option, spelling); };
    std::vector<std::string> out;
    if (run.along) {
        const auto f = named(given, {O::Planner, O::Time, O::Iterations, O::Seed, O::MaxMemory, O::Objective}, spelling);
        if (!f.empty())
            out.push_back(listed(f) + have(f) + " no effect with " + name(O::Along) +
                          ": the given pose path is scheduled, not planned");
    } else if (!run.roadmap && has(given, O::Iterations) && has(given, O::Time)) {
        out.push_back(name(O::Time) + " has no effect with " + name(O::Iterations) +
                      ": the work budget replaces the time limit");
    }
    if (run.duration && !run.along) {
        const auto f = named(given, {O::SwitchCost, O::Schedule}, spelling);
        if (!f.empty())
            out.push_back(listed(f) + have(f) + " no effect with " + name(O::Objective) +
                          " duration: the cost is the timed duration in seconds, and both schedules are tried");
    }
    if (!run.timed) {
        // --schedule time and the duration objective time every candidate: the limits count there.
        const auto f = run.by_time || run.duration ? named(given, {O::Rate, O::Dt}, spelling)
                                   : named(given, {O::Rate, O::Dt, O::Blend, O::MaxJointJerk, O::MaxJointVelocity,
                                                   O::MaxJointAcceleration, O::SwitchDuration},
                                           spelling);
        if (!f.empty())
            out.push_back(listed(f) + have(f) + " no effect without " + name(O::Timed) + " (no timed path is made)");
    }
    return out;
}

std::vector<std::string> unusual_thresholds(const Thresholds& thresholds, Spelling spelling) {
    const double psi = thresholds.max_psi_deg;
    const std::string name = spelling == Spelling::Cli ? "--max-psi" : "max_psi";
    if (psi <= kPi / 2.0) {
        char degrees[32];
        std::snprintf(degrees, sizeof degrees, "%.4g", psi * 180.0 / kPi);  // a hint: 4 digits
        return {name + " is in degrees: psi < " + format_double(psi) +
                " deg holds almost nowhere, so (nearly) every pose is invalid; if " + format_double(psi) +
                " was meant in radians, that is " + max_psi_set(degrees, spelling)};
    }
    if (psi < 5.0) {
        // psi < 5 deg holds in some mode at 0-8 % of the reachable positions of the
        // paper's mechanism for phi in [-60, 60] deg (psi < 20 deg: up to 99.7 %).
        return {max_psi_set(format_double(psi), spelling) +
                " deg leaves few valid poses (the paper's threshold is 75 deg)"};
    }
    // No such check for min_inv_kappa: every value of its range [0, 1) is met somewhere
    // (kappa_F^-1 > 0.6 holds in some mode at 69-94 % of the reachable positions of the
    // paper's mechanism for phi in [-60, 60] deg), and it has no unit to confuse.
    return {};
}

}  // namespace vam::io
