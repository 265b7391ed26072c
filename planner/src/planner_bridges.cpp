// plan()'s bridges to the lattice baseline and to the simplifier of the path layer
// (vam/path/simplify.hpp).

#include <charconv>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <ompl/util/Time.h>

#include "planner_internal.hpp"
#include "vam/base/number_text.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/lattice.hpp"
#include "vam/planner/planner.hpp"
#include "vam/path/simplify.hpp"

namespace vam::planner::detail {

namespace {
/// The whole text as a number of type T, or nothing.
template <class T>
std::optional<T> parse_whole(const std::string& text) {
    T value{};
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    return value;
}

template <class T>
T lattice_param(const std::string& name, const std::string& text, const char* what) {
    const std::optional<T> v = parse_whole<T>(text);
    if (!v) throw_invalid("planner_params." + name, "\"" + text + "\" is not " + what);
    return *v;
}

/// The request's lattice parameters applied to `options`.
void apply_lattice_params(const std::map<std::string, std::string>& params, LatticeOptions& options) {
    for (const auto& [name, value] : params) {
        if (name == "xy_resolution") options.xy_resolution = lattice_param<double>(name, value, "a number");
        else if (name == "phi_resolution_deg") options.phi_resolution_deg = lattice_param<double>(name, value, "a number");
        else if (name == "connect_radius") options.connect_radius = lattice_param<int>(name, value, "a decimal integer");
        else if (name == "max_expansions")
            options.max_expansions = lattice_param<std::size_t>(name, value, "a decimal integer");
        else {
            throw_invalid("planner_params." + name, "not a parameter of the lattice (its parameters: xy_resolution, "
                                                    "phi_resolution_deg, connect_radius, max_expansions)");
        }
    }
    try {
        options.validate();
    } catch (const Error& e) {
        throw_invalid("planner_params." + e.field(), e.reason());
    }
}

}  // namespace

std::vector<PlannerParameter> lattice_parameters() {
    const LatticeOptions d;
    const auto text = [](double v) { return short_number_text(v); };
    return {{"connect_radius", std::to_string(d.connect_radius), "1:1:4"},
            {"max_expansions", std::to_string(d.max_expansions), ""},
            {"phi_resolution_deg", text(d.phi_resolution_deg), "360 / it an integer"},
            {"xy_resolution", text(d.xy_resolution), "> 0"}};
}

PlannerRun run_lattice(const PlanRequest& request, ModeSet, ModeSet) {
    LatticeOptions options;
    options.start_mode = request.start_mode;
    options.goal_mode = request.goal_mode;
    // The lattice is deterministic; a work budget bounds its search instead of samples.
    if (request.iterations > 0) options.max_expansions = request.iterations;
    options.max_memory_mb = request.max_memory_mb;
    // Within the request's time, as every planner (a work budget replaces it).
    if (request.iterations == 0) options.time_limit_s = request.time_limit_s;
    // The wall-clock cap holds with a work budget too.
    if (request.max_wall_time_s > 0.0 && !(options.time_limit_s > 0.0 && options.time_limit_s <= request.max_wall_time_s))
        options.time_limit_s = request.max_wall_time_s;
    options.cancel = request.cancel;
    apply_lattice_params(request.planner_params, options);
    // The default spacing is reached coarse to fine, so that a short --time still
    // returns a path; a spacing the caller sets is searched alone (docs/planner.md).
    const bool spacing_given =
        request.planner_params.count("xy_resolution") > 0 || request.planner_params.count("phi_resolution_deg") > 0;
    const ompl::time::point t0 = ompl::time::now();
    const LatticeResult lattice = spacing_given
                                      ? plan_lattice(request.settings, request.start, request.goal, options)
                                      : plan_lattice_coarse_to_fine(request.settings, request.start, request.goal, options);
    PlannerRun run;
    run.planning_time_s = ompl::time::seconds(ompl::time::now() - t0);
    run.solved = lattice.solved;
    run.memory_mb = static_cast<double>(lattice.memory_bytes) / 1e6;
    if (lattice.xy_resolution > 0.0)  // 0: no level ran (the budget was gone before the first)
        run.lattice = LatticeSpacing{lattice.xy_resolution, lattice.phi_resolution_deg};
    if (run.solved) {
        run.path = lattice.path;
        run.time_to_first_s = lattice.time_to_first_s >= 0.0 ? lattice.time_to_first_s : run.planning_time_s;
    } else {
        run.reason = "lattice: " + lattice.reason;
    }
    return run;
}

ModePath simplify_for_plan(const ModePath& path, const PlanningSettings& settings, unsigned seed) {
    SimplifyOptions options;
    options.seed = seed;
    return simplify_path(settings, path, options);
}

}  // namespace vam::planner::detail
