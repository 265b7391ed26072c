#include "vam/requests/options.hpp"

#include <algorithm>
#include <stdexcept>

#include "vam/design/search.hpp"
#include "vam/io/number_format.hpp"
#include "vam/validity/workspace.hpp"
#include "vam/path/settings.hpp"

namespace vam::requests {
namespace {

using T = OptionType;

/// The bounds keep every accepted input within about 1 GB of memory and within its
/// budget (docs/robustness.md, "Soak"); each reason says what a larger value would do.
std::vector<OptionSpec> make_table() {
    const std::vector<std::string> plan{"plan"};
    // vam indices and vam workspace: the analyses of poses and of the workspace.
    const std::vector<std::string> analysis{"indices", "workspace"};
    const std::vector<std::string> with_analysis{"plan", "indices", "workspace", "build"};
    const std::string outputs = "an output file of the program; Python returns the document, the server sends it";
    std::vector<OptionSpec> t;
    const auto add = [&t](OptionSpec s) { t.push_back(std::move(s)); };

    // The model: geometry, scene, index and thresholds.
    add({"geometry", "--geometry", T::Document, "", -1e308, 1e308, false, false, "",
         "Geometry file (JSON, docs/conventions.md section 1)", "", {"plan", "build"}, kCli | kPython,
         "the server plans on the geometry it was started with (vam serve --geometry)", {}});
    add({"geometry", "--geometry", T::Document, "", -1e308, 1e308, false, false, "",
         "Geometry file (JSON, docs/conventions.md section 1)", "", analysis, kCli,
         "Python's mech.indices and mech.workspace_tables are methods of the mechanism; the server analyses the "
         "geometry it was started with",
         {}});
    add({"scene", "--scene", T::Document, "", -1e308, 1e308, false, false, "",
         "Scene file (JSON, docs/conventions.md section 7): obstacles, link and platform widths, clearance", "",
         {"plan", "indices"}, kEveryFrontEnd, "", {}});
    add({"scene", "--scene", T::Document, "", -1e308, 1e308, false, false, "",
         "Scene file (JSON, docs/conventions.md section 7): obstacles, link and platform widths, clearance", "",
         {"workspace"}, kCli | kServer,
         "the paper's tables ignore feasibility: Python's workspace_tables takes no scene; the server's /api/map "
         "does",
         {}});
    add({"scene", "--scene", T::Document, "", -1e308, 1e308, false, false, "",
         "Scene file (JSON, docs/conventions.md section 7): obstacles, link and platform widths, clearance", "",
         {"build"}, kCli | kPython, "the server loads a built roadmap (vam serve --roadmap)", {}});
    add({"min_inv_kappa", "--min-inv-kappa", T::Real, "", -1e308, 1e308, false, false, "0.15",
         "Validity needs kappa_F^-1 above this", "", with_analysis, kCli | kPython,
         "the server serves one model: its thresholds are those it was started with", {}});
    add({"max_psi", "--max-psi", T::Real, "deg", -1e308, 1e308, false, false, "75",
         "Validity needs psi below this (degrees)", "", with_analysis, kCli | kPython,
         "the server serves one model: its thresholds are those it was started with", {}});
    add({"index", "--index", T::Text, "", -1e308, 1e308, false, false, "J",
         "Condition index: J (kinematic Jacobian, the paper's) or A (direct Jacobian)", "", with_analysis,
         kCli | kPython,
         "the server serves one model: its index is the default", {"J", "A"}});
    add({"length", "--length", T::Real, "", -1e308, 1e308, false, false, "",
         "Normalising length of the index (default: rho for J, 8 for A)", "", with_analysis, kCli | kPython,
         "the server serves one model: its index is the default", {}});

    // The query.
    add({"start", "--start", T::Pose, "", -1e308, 1e308, false, false, "", "Start pose X,Y,PHI (PHI in degrees)", "",
         plan, kEveryFrontEnd, "", {}});
    add({"goal", "--goal", T::Pose, "", -1e308, 1e308, false, false, "", "Goal pose X,Y,PHI (PHI in degrees)", "",
         plan, kEveryFrontEnd, "", {}});
    add({"start_mode", "--start-mode", T::Integer, "", 0, 8, false, false, "0",
         "Actuating mode at the start, 1-8 (0: free)", "actuating modes are 1 to 8", plan, kEveryFrontEnd, "", {}});
    add({"goal_mode", "--goal-mode", T::Integer, "", 0, 8, false, false, "0",
         "Actuating mode at the goal, 1-8 (0: free)", "actuating modes are 1 to 8", plan, kEveryFrontEnd, "", {}});
    add({"modes", "--modes", T::Modes, "", -1e308, 1e308, false, false, "",
         "Actuating modes the path may use, e.g. 1 or 2,3,4 (default: all eight; one mode: no switches)", "", plan,
         kEveryFrontEnd, "", {}});
    add({"along", "--along", T::Poses, "", -1e308, 1e308, false, false, "",
         "Schedule actuating modes along a given pose path (CSV with header x,y,phi_deg) instead of planning one", "",
         plan, kCli | kPython, "the server plans between a start and a goal", {}});

    // The planner and its budget.
    add({"time", "--time", T::Real, "s", 0.0, 1e6, true, false, "1",
         "Planning time limit in seconds (ignored with --iterations)", "a budget of more than 11 days is no budget",
         plan, kEveryFrontEnd, "", {}});
    add({"iterations", "--iterations", T::Integer, "", 0, 1e9, false, false, "0",
         "Work budget instead of time: planner iterations (vamrm: roadmap samples); makes the result depend on the "
         "seed alone",
         "vamrm runs about 1e5 iterations a second on the demonstration query: 1e9 take hours", plan, kEveryFrontEnd,
         "", {}});
    add({"seed", "--seed", T::Integer, "", 1, 4294967295.0, false, false, "1",
         "Seed of OMPL's random generator (>= 1)", "the random generators take a 32-bit seed", plan, kEveryFrontEnd,
         "", {}});
    add({"max_memory", "--max-memory", T::Real, "MB", kMinMemoryBudgetMb, 1e6, false, false,
         io::format_double(kDefaultMemoryBudgetMb),
         "Memory budget of the planner's own data in MB (vamrm prunes its roadmap to stay within it; the lattice "
         "stops at it)",
         "below 16 MB no roadmap is worth building; above, 1 TB, beyond any machine's memory", plan, kCli | kPython,
         "the server bounds each plan's memory itself", {}});
    add({"switch_cost", "--switch-cost", T::Real, "", 0.0, 1e6, false, false, "1",
         "Cost of one actuating-mode switch (cost = length + C x switches)",
         "a switch costing more than 1e6 outweighs any path in the workspace (path lengths are below 1e3); larger "
         "values only overflow the cost sums",
         plan, kEveryFrontEnd, "", {}});
    add({"planner", "--planner", T::Text, "", -1e308, 1e308, false, false, "vamrm", "Planner", "", plan,
         kEveryFrontEnd, "", {}});
    add({"planner_params", "--planner-param", T::Params, "", -1e308, 1e308, false, false, "",
         "Set a planner parameter, NAME=VALUE (repeatable; --planner-help lists them)", "", plan, kEveryFrontEnd, "",
         {}});
    add({"objective", "--objective", T::Text, "", -1e308, 1e308, false, false, "length",
         "length: length + switch cost; clearance: also keeps away from the thresholds; duration: the shortest timed "
         "trajectory (cost in s)",
         "", plan, kEveryFrontEnd, "", {"length", "clearance", "duration"}});
    add({"schedule", "--schedule", T::Choice, "", -1e308, 1e308, false, false, "switches",
         "How modes are chosen along the path: 'switches' (fewest switches, then clutch changes), 'time' (the "
         "shortest timed trajectory, switch holds included) or 'stiffness' (the smallest peak deflection under "
         "--process-wrench, then the fewest switches)",
         "", plan, kEveryFrontEnd, "", {"switches", "time", "stiffness"}});
    add({"roadmap", "--roadmap", T::Text, "", -1e308, 1e308, false, false, "",
         "Plan on a prepared roadmap file (vam roadmap build) instead of planning from scratch; --geometry and "
         "thresholds, when given, must be the file's; another --scene repairs the roadmap for it (plan.json's "
         "roadmap_repair says what was re-checked and dropped)",
         "", plan, kCli, "Python plans on a roadmap with vam.Roadmap; the server with vam serve --roadmap", {}});

    // The timing.
    add({"trajectory", "--trajectory", T::Text, "", -1e308, 1e308, false, false, "",
         "Also time the path and write the joint trajectory as CSV, columns t,x,y,phi_deg,mode,q1..3,alpha1..3,"
         "delta1..3, then motor1..3 under the parallelogram drive, tau1..3 with a payload or a dynamics object, "
         "then xd,yd,phid_deg_s,xdd,ydd,phidd_deg_s2 and drive1..3, the joint each leg drives (1: its first, "
         "alpha_i; 2: its second), then dx,dy,dphi_deg with --process-wrench (geometry units, s, degrees)",
         "", plan, kCli | kPython, "the server times every solved plan", {}});
    add({"rate", "--rate", T::Real, "Hz", 1e-3, 1e4, false, false, "100",
         "Trajectory sample rate, samples per second (plus a row at every rest instant)",
         "faster than any servo loop, a rate only multiplies the samples (and far faster, the period vanishes beside "
         "the clock: 1e20 Hz gave 3 rows); slower, a sample is more than 1000 s from the next",
         plan, kEveryFrontEnd, "", {}});
    add({"dt", "--dt", T::Real, "s", 1e-4, 1e3, false, false, "",
         "Trajectory sample period, seconds (instead of --rate)", "the bounds of --rate, 1e-3 to 1e4 Hz", plan,
         kEveryFrontEnd, "", {}});
    add({"blend", "--blend", T::Real, "", 0.0, 1e3, false, false, "",
         "Corner blends pass within this distance (path metric) of each waypoint; 0: stop at every corner. Default "
         "0.1 with --along; planned paths are blended as far as validity allows unless given",
         "the workspace is smaller than 1e3 in the path metric", plan, kEveryFrontEnd, "", {}});
    add({"max_joint_jerk", "--max-joint-jerk", T::Joints, "deg/s^3", 1.0, 1e10, false, true, "0",
         "Jerk limit of the actuated joints, degrees per second cubed: one number for all three, or one per joint "
         "(legs 1-3; 0: none, for all three or none; default: the geometry's actuator_limits, else 0)",
         "the jerk-limited timing costs time in proportion to the duration, which grows as the limit falls", plan,
         kEveryFrontEnd, "", {}});
    add({"max_joint_velocity", "--max-joint-velocity", T::Joints, "deg/s", 0.1, 1e6, false, false, "45",
         "Velocity limit of the actuated joints, degrees per second: one number for all three, or one per joint "
         "(legs 1-3; default: the geometry's actuator_limits, else 45)",
         "slower joints make trajectories of hours whose timing exhausts memory; faster is beyond any actuator", plan,
         kEveryFrontEnd, "", {}});
    add({"max_joint_acceleration", "--max-joint-acceleration", T::Joints, "deg/s^2", 0.01, 1e8, false, false, "90",
         "Acceleration limit of the actuated joints, degrees per second squared: one number for all three, or one "
         "per joint (legs 1-3; default: the geometry's actuator_limits, else 90)",
         "the same: the duration grows as the limit falls", plan, kEveryFrontEnd, "", {}});
    add({"switch_duration", "--switch-duration", T::Real, "s", 0.0, 3600, false, false, "0.5",
         "Time the mechanism stands still at each switch while the clutches change, seconds",
         "a clutch change of more than an hour; longer ones would swamp the trajectory's clock", plan, kEveryFrontEnd,
         "", {}});
    add({"payload", "--payload", T::Triple, "", 0.0, 1e9, false, false, "",
         "Wrench FX,FY,MZ on the platform at P (N and N m with a dynamics object, else the geometry's units): adds "
         "the static actuator torques tau = J^T w",
         "each component's magnitude; the static torques J^T w must stay finite in every pose", plan, kEveryFrontEnd,
         "", {}});
    // Stiffness (docs/elastostatics.md, "Planning with stiffness").
    add({"process_wrench", "--process-wrench", T::Triple, "", 0.0, 1e9, false, false, "",
         "Process wrench FX,FY,MZ on the platform at P, N and N m (needs an elastostatics object in the geometry): "
         "plan.json and the trajectory CSV give P's deflection under it (dx,dy,dphi_deg); --max-deflection bounds it",
         "each component's magnitude; the deflections C w must stay finite", plan, kEveryFrontEnd, "", {}});
    add({"max_deflection", "--max-deflection", T::Real, "geometry units", 0.0, 1e6, true, false, "",
         "Bound on P's deflection |(dx, dy)| under --process-wrench, in the geometry's length units as vam indices "
         "--process-wrench reports dx,dy (planning keeps within 99 % of it; the re-check applies it exactly)",
         "a bound a million times the unit of length bounds nothing a mechanism can reach", plan, kEveryFrontEnd, "",
         {}});

    // Outputs and help of the program.
    add({"out", "--out", T::Text, "", -1e308, 1e308, false, false, "plan.json", "Output JSON file", "", plan, kCli,
         outputs, {}});
    add({"svg", "--svg", T::Text, "", -1e308, 1e308, false, false, "", "Also draw the plan as SVG into this file", "",
         plan, kCli, outputs, {}});
    add({"animate", "--animate", T::Text, "", -1e308, 1e308, false, false, "",
         "Also write a self-contained HTML page that plays the trajectory", "", plan, kCli, outputs, {}});
    add({"planner_help", "--planner-help", T::Flag, "", -1e308, 1e308, false, false, "",
         "List the planners and their parameters, then exit", "", plan, kCli,
         "the program's own help; Python has vam.planners()", {}});
    add({"list_planners", "--list-planners", T::Flag, "", -1e308, 1e308, false, false, "",
         "Print the planners' names, one a line, then exit", "", plan, kCli,
         "the program's own help; Python has vam.planners()", {}});

    // vam indices and vam workspace (the model options above are theirs too).
    add({"input", "--input", T::Text, "", -1e308, 1e308, false, false, "-", "Input CSV file ('-' for stdin)", "",
         {"indices"}, kCli, "Python's mech.indices takes arrays x, y, phi_deg, mode; the server a body's poses and mode",
         {}});
    add({"process_wrench", "--process-wrench", T::Triple, "", 0.0, 1e9, false, false, "",
         "Process wrench FX,FY,MZ on the platform at P, N and N m (needs an elastostatics object in the geometry, "
         "docs/elastostatics.md): indices adds P's deflection dx,dy,dphi_deg under it (geometry units, degrees), "
         "workspace draws its deflection maps",
         "each component's magnitude; the deflections C w must stay finite", analysis, kCli,
         "Python gives mech.compliance and mech.deflection; the server's POST /api/indices takes process_wrench", {}});
    const std::string tables_only =
        "the server's /api/map draws one map, not the tables (its own phi_deg and grid, defaults 0 and 101)";
    add({"table", "--table", T::Choice, "", -1e308, 1e308, false, false, "both", "Which table: 2, 3 or both", "",
         {"workspace"}, kCli | kPython, tables_only, {"2", "3", "both"}});
    add({"phi_deg", "--phi", T::Real, "deg", -1e6, 1e6, false, false, "17.5", "Orientation of Table 2 (degrees)",
         "an orientation is taken modulo 360 deg; beyond a million degrees its digits are lost", {"workspace"},
         kCli | kPython, tables_only, {}});
    add({"grid", "--grid", T::Integer, "nodes a side", -1e308, 4001, false, false, "401",
         "Positions along the longer side of the box (square cells), at least " +
             std::to_string(PositionGrid::kMinGridSize) + " (Python's workspace_tables: default 801)",
         "16 M positions, the maps' memory guard", {"workspace"}, kCli | kPython, tables_only, {}});
    add({"phi_step_deg", "--phi-step", T::Real, "deg", -1e308, 1e308, false, false, "1",
         "Orientation step of Table 3 over [5, 25] degrees", "", {"workspace"}, kCli | kPython, tables_only, {}});
    add({"threads", "--threads", T::Integer, "", -1e308, 256, false, false, "2", "Worker threads",
         "more threads than any machine's cores", {"workspace"}, kCli | kPython, tables_only, {}});
    add({"svg", "--svg", T::Text, "", -1e308, 1e308, false, false, "",
         "Write the maps of Figures 3 and 4 into this folder (created if missing)", "", {"workspace"}, kCli,
         "Python's workspace_tables returns the maps as arrays (maps=True)", {}});
    add({"json", "--json", T::Text, "", -1e308, 1e308, false, false, "", "Write the tables as JSON to this file", "",
         {"workspace"}, kCli, "Python's workspace_tables returns the document", {}});
    // Forward kinematics: readings of the actuated joints to poses (docs/forward-kinematics.md).
    const std::vector<std::string> forward{"forward"};
    add({"geometry", "--geometry", T::Document, "", -1e308, 1e308, false, false, "",
         "Geometry file (JSON, docs/conventions.md section 1)", "", forward, kCli | kPython,
         "the server answers on the geometry it was started with (vam serve --geometry)", {}});
    add({"input", "--input", T::Text, "", -1e308, 1e308, false, false, "-",
         "Input CSV file with the columns mode,q1,q2,q3 (degrees; other columns ignored), '-' for stdin", "", forward,
         kCli, "Python and the server take the readings as arrays and JSON", {}});
    add({"working_mode", "--working-mode", T::Choice, "", -1e308, 1e308, false, false, "",
         "Keep only the solutions in this working mode, e.g. +++ (default: every working mode)", "", forward,
         kEveryFrontEnd, "", {"+++", "++-", "+-+", "+--", "-++", "-+-", "--+", "---"}});
    add({"track", "--track", T::Flag, "", -1e308, 1e308, false, false, "",
         "Follow one assembly mode from --start: one pose per row, continuous with the row before", "", forward,
         kCli, "Python tracks with Mechanism.track_forward; the server solves readings one by one", {}});
    add({"start", "--start", T::Pose, "", -1e308, 1e308, false, false, "",
         "Start pose X,Y,PHI of --track (PHI in degrees): a solution of the first row", "", forward, kCli | kPython,
         "the server does not track", {}});

    // vam design (docs/design.md); the lower bounds are the search's own, which names them.
    const std::string cli_only = "a command of the program only";
    const std::vector<std::string> design{"design"};
    const design::SearchSettings search;
    add({"design", "--design", T::Text, "", -1e308, 1e308, false, false, "",
         "Design file (JSON): variables, bounds, limits, thresholds, phi range", "", design, kCli, cli_only, {}});
    add({"criterion", "--criterion", T::Choice, "", -1e308, 1e308, false, false, "",
         "both (kappa and psi in the same mode), psi or kappa; overrides the design file (default both)", "", design,
         kCli, cli_only, {"both", "psi", "kappa"}});
    add({"seed", "--seed", T::Integer, "", -1e308, 4294967295.0, false, false, "1", "Seed of the global optimiser",
         "the random generators take a 32-bit seed", design, kCli, cli_only, {}});
    add({"budget", "--budget", T::Integer, "evaluations", -1e308, 100000, false, false, std::to_string(search.budget),
         "Objective evaluations of the search", "each evaluation maps a workspace", design, kCli, cli_only, {}});
    add({"threads", "--threads", T::Integer, "", -1e308, 256, false, false, "2", "Worker threads",
         "more threads than any machine's cores", design, kCli, cli_only, {}});
    add({"global_grid", "--global-grid", T::Integer, "nodes a side", -1e308, 4001, false, false,
         std::to_string(search.global_grid), "Position grid (nodes along the longer side) of the global stage",
         "the maps' memory guard", design, kCli, cli_only, {}});
    add({"local_grid", "--local-grid", T::Integer, "nodes a side", -1e308, 4001, false, false,
         std::to_string(search.local_grid),
         "Position grid of the local stage (the refining stages: two and four times as fine)", "the maps' memory guard",
         design, kCli, cli_only, {}});
    add({"out", "--out", T::Text, "", -1e308, 1e308, false, false, "", "Best geometry (a geometry file; required)", "",
         design, kCli, cli_only, {}});
    add({"report", "--report", T::Text, "", -1e308, 1e308, false, false, "",
         "Report (JSON; required); the SVGs are written beside it", "", design, kCli, cli_only, {}});
    // vam roadmap build and Python's vam.Roadmap.build (docs/planner.md, "Prepared roadmaps").
    const std::vector<std::string> build{"build"};
    const std::string built_once = "the server loads a built roadmap (vam serve --roadmap)";
    add({"time", "--time", T::Real, "s", 0.0, 1e6, true, false, "10", "Build time in seconds (ignored with --samples)",
         "a budget of more than 11 days is no budget", build, kCli | kPython, built_once, {}});
    add({"samples", "--samples", T::Integer, "", 1, 1e8, false, false, "",
         "Poses to draw instead of a time budget; makes the roadmap depend on the seed alone",
         "the roadmap stops at --max-memory long before", build, kCli | kPython, built_once, {}});
    add({"seed", "--seed", T::Integer, "", 1, 4294967295.0, false, false, "1", "Seed of the pose sequence",
         "the random generators take a 32-bit seed", build, kCli | kPython, built_once, {}});
    add({"neighbours", "--neighbours", T::Integer, "", 1, 1000, false, false, "15",
         "Nearest poses each pose is joined to", "each pose is joined to at most 1000 others", build, kCli | kPython,
         built_once, {}});
    add({"max_memory", "--max-memory", T::Real, "MB", kMinMemoryBudgetMb, 1e6, false, false, "160",
         "The build stops when the roadmap would exceed this, MB", "1 TB, beyond any machine's memory", build,
         kCli | kPython, built_once, {}});
    add({"out", "--out", T::Text, "", -1e308, 1e308, false, false, "", "Roadmap file to write (required)", "", build,
         kCli, "Python's Roadmap.build returns the roadmap (rm.save writes it)", {}});
    add({"quiet", "--quiet", T::Flag, "", -1e308, 1e308, false, false, "",
         "No progress lines on stderr, no summary line (as vam --quiet)", "", build, kCli,
         "Python prints no progress", {}});
    // vam serve's own settings (the server's limits: docs/serve.md).
    const std::vector<std::string> serve{"serve"};
    add({"port", "--port", T::Integer, "", 0, 65535, false, false, "", "", "a TCP port number", serve, kCli, cli_only, {}});
    add({"max_body", "--max-body", T::Integer, "bytes", 1, 1e9, false, false, "", "",
         "a body is held in memory whole; 1 GB is beyond any request the page or the API makes", serve, kCli, cli_only, {}});
    add({"max_plan_time", "--max-plan-time", T::Real, "s", 0.0, 1e308, true, false, "", "",
         "any finite cap: each plan's own time is bounded by the time option", serve, kCli, cli_only, {}});
    add({"plan_wait", "--plan-wait", T::Real, "s", 0.0, 1e6, false, false, "", "",
         "a wait of more than 11 days is no limit", serve, kCli, cli_only, {}});
    add({"threads", "--threads", T::Integer, "", 1, 1024, false, false, "", "",
         "each thread holds a connection; more than 1024 passes a process's usual file limit", serve, kCli, cli_only, {}});
    add({"request_timeout", "--request-timeout", T::Real, "s", 0.1, 86400, false, false, "", "",
         "shorter than a round trip on a slow network, or longer than a day", serve, kCli, cli_only, {}});
    add({"request_memory", "--request-memory", T::Real, "MB", 1, 1e7, false, false, "", "",
         "10 TB, beyond any machine's memory", serve, kCli, cli_only, {}});
    add({"seed", "--seed", T::Integer, "", -1e308, 4294967295.0, false, false, "", "",
         "the random generators take a 32-bit seed", {"serve"}, kCli,
         cli_only, {}});
    return t;
}

}  // namespace

bool OptionSpec::in(const std::string& command) const {
    return std::find(commands.begin(), commands.end(), command) != commands.end();
}

const std::vector<OptionSpec>& option_table() {
    static const std::vector<OptionSpec> table = make_table();
    return table;
}

const OptionSpec& option(const std::string& command, const std::string& name, Spelling spelling) {
    for (const OptionSpec& o : option_table()) {
        if (o.in(command) && o.name(spelling) == name) return o;
    }
    throw std::logic_error("the option table has no " + name + " for " + command);
}

std::vector<const OptionSpec*> options_of(const std::string& command, FrontEnd front_end) {
    std::vector<const OptionSpec*> out;
    for (const OptionSpec& o : option_table()) {
        if (o.in(command) && o.taken_by(front_end)) out.push_back(&o);
    }
    return out;
}

std::string bounds_text(const OptionSpec& s) {
    const bool numeric = s.type == OptionType::Real || s.type == OptionType::Integer || s.type == OptionType::Triple ||
                         s.type == OptionType::Joints;
    if (!numeric) return "";
    const bool low = s.min > -1e308, high = s.max < 1e308;
    const std::string unit = s.unit.empty() ? "" : " " + s.unit;
    if (s.type == OptionType::Triple && high) return "(each |component| <= " + io::format_double(s.max) + unit + ")";
    if (low && high) {
        return "(" + std::string(s.zero_ok ? "0 or " : "") + io::format_double(s.min) + (s.min_exclusive ? " < " : " to ") +
               (s.min_exclusive ? "value <= " : "") + io::format_double(s.max) + unit + ")";
    }
    if (high) return "(at most " + io::format_double(s.max) + unit + ")";
    if (low) return "(" + std::string(s.min_exclusive ? "above " : "at least ") + io::format_double(s.min) + unit + ")";
    return "";
}

namespace {

const char* type_text(OptionType type) {
    using T = OptionType;
    switch (type) {
        case T::Real: return "real";
        case T::Integer: return "integer";
        case T::Choice: return "choice";
        case T::Text: return "text";
        case T::Triple: return "triple";
        case T::Joints: return "joints";
        case T::Pose: return "pose";
        case T::Modes: return "modes";
        case T::Params: return "params";
        case T::Poses: return "poses";
        case T::Document: return "document";
        case T::Flag: return "flag";
    }
    return "text";
}

}  // namespace

nlohmann::json option_document(const OptionSpec& o) {
    using nlohmann::json;
    json front_ends = json::array();
    if (o.taken_by(kCli)) front_ends.push_back("cli");
    if (o.taken_by(kPython)) front_ends.push_back("python");
    if (o.taken_by(kServer)) front_ends.push_back("server");
    return {{"key", o.key},
            {"flag", o.flag},
            {"type", type_text(o.type)},
            {"unit", o.unit},
            {"min", o.min > -1e308 ? json(o.min) : json(nullptr)},
            {"max", o.max < 1e308 ? json(o.max) : json(nullptr)},
            {"min_exclusive", o.min_exclusive},
            {"zero_ok", o.zero_ok},
            {"default", o.default_text.empty() ? json(nullptr) : json(o.default_text)},
            {"help", o.help},
            {"bounds", bounds_text(o)},
            {"why", o.why},
            {"commands", o.commands},
            {"front_ends", front_ends},
            {"only_some", o.only_some},
            {"choices", o.choices}};
}

}  // namespace vam::requests
