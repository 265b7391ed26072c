#include "vam/design/search.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include <nlopt.hpp>

#include "vam/base/error.hpp"

namespace vam::design {

void SearchSettings::validate() const {
    if (budget < 1 || budget > 100000) throw_invalid("budget", "must lie in [1, 100000] evaluations, got " + std::to_string(budget));
    if (!(global_share >= 0.0 && global_share <= 1.0)) throw_invalid("global_share", "must lie in [0, 1]");
    for (const auto& [field, g] : {std::pair<const char*, int>{"global_grid", global_grid}, {"local_grid", local_grid}}) {
        if (g < PositionGrid::kMinGridSize || g > PositionGrid::kMaxGridSize) {
            throw_invalid(field, "must lie in [" + std::to_string(PositionGrid::kMinGridSize) + ", " +
                                     std::to_string(PositionGrid::kMaxGridSize) + "], got " + std::to_string(g));
        }
    }
    if (threads < 1 || threads > 256) throw_invalid("threads", "must lie in [1, 256], got " + std::to_string(threads));
}

const char* describe(StageStop stop) noexcept {
    switch (stop) {
        case StageStop::Budget: return "used its share of the budget";
        case StageStop::Converged: return "converged, its steps below NLopt's tolerance of a thousandth of each variable's range";
        case StageStop::RoundOff: return "stopped on round-off, NLopt making no progress";
        case StageStop::Skipped: return "did not run, the stages before it having used its share";
    }
    return "";
}

const char* to_string(StageStop stop) noexcept {
    switch (stop) {
        case StageStop::Budget: return "budget";
        case StageStop::Converged: return "converged";
        case StageStop::RoundOff: return "round-off";
        case StageStop::Skipped: return "skipped";
    }
    return "";
}

std::string SearchResult::early_stop() const {
    const int used = static_cast<int>(evaluations.size());
    if (used >= budget) return "";
    if (stages.empty()) return "every variable is fixed: nothing to search";
    const StageReport* last = nullptr;
    for (const StageReport& s : stages) {
        if (s.evaluations > 0) last = &s;
    }
    if (last == nullptr) return "no stage ran";
    return "the " + last->name + " stage " + describe(last->stop) + "; " + std::to_string(budget - used) +
           " of the budget unused";
}

namespace {

RdwSettings rdw_settings(const DesignProblem& problem, int threads) {
    RdwSettings r;
    r.criterion = problem.criterion;
    r.thresholds = problem.thresholds;
    r.sweep = problem.sweep;
    r.threads = threads;
    return r;
}

// The objective over the free variables at one position grid, logging every call.
// The radius is piecewise constant in the variables (it moves in grid steps), so
// the optimisers get no gradient; an impossible geometry scores 0.
struct Stage {
    const DesignProblem& problem;
    const SearchSettings& settings;
    std::vector<int> free;
    std::string name;
    int grid;
    std::vector<Evaluation>& log;
    double best = -1.0;
    DesignPoint best_point{};
    int calls = 0;

    DesignPoint point_of(const std::vector<double>& x) const {
        DesignPoint p = problem.centre();
        for (std::size_t k = 0; k < free.size(); ++k) {
            const Variable& v = problem.variables[free[k]];
            p[free[k]] = std::clamp(x[k], v.lo, v.hi);
        }
        return p;
    }

    double operator()(const std::vector<double>& x) {
        const DesignPoint p = point_of(x);
        double radius = 0.0;
        try {
            RdwSettings r = rdw_settings(problem, settings.threads);
            r.grid = grid;
            radius = regular_dextrous_workspace(Mechanism(problem.geometry_at(p)), r).vam.radius;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
        }
        if (radius > best) {
            best = radius;
            best_point = p;
        }
        ++calls;
        const double overall = std::max(radius, log.empty() ? 0.0 : log.back().best_overall);
        log.push_back(Evaluation{name, grid, p, radius, best, overall});
        if (settings.progress) settings.progress(static_cast<int>(log.size()), log.back());
        return radius;
    }
};

double call_stage(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
    return (*static_cast<Stage*>(data))(x);
}

// Runs `algorithm` on the stage from x for at most `evaluations` calls. NLopt's own
// stopping (tolerances, round-off) ends the stage early; the stage keeps the best.
// Returns why it ended.
StageStop optimise(Stage& stage, nlopt::algorithm algorithm, std::vector<double> x, int evaluations, double initial_step) {
    const std::size_t n = stage.free.size();
    nlopt::opt opt(algorithm, static_cast<unsigned>(n));
    std::vector<double> lo(n), hi(n), step(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Variable& v = stage.problem.variables[stage.free[k]];
        lo[k] = v.lo, hi[k] = v.hi, step[k] = initial_step * (v.hi - v.lo);
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_max_objective(call_stage, &stage);
    opt.set_maxeval(evaluations);
    // Below a thousandth of the range the radius cannot change at any grid used here.
    std::vector<double> xtol(n);
    for (std::size_t k = 0; k < n; ++k) xtol[k] = 1e-3 * (hi[k] - lo[k]);
    opt.set_xtol_abs(xtol);
    if (algorithm != nlopt::GN_CRS2_LM) opt.set_initial_step(step);
    double value = 0.0;
    nlopt::result result = nlopt::MAXEVAL_REACHED;
    try {
        result = opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
        return StageStop::RoundOff;
    } catch (const nlopt::forced_stop&) {
        return StageStop::RoundOff;
    }
    // NLopt counts its calls as the stage does; a stage that used its share ran to the budget
    // whatever NLopt reports.
    if (result == nlopt::MAXEVAL_REACHED || stage.calls >= evaluations) return StageStop::Budget;
    return StageStop::Converged;
}

}  // namespace

DesignReport evaluate_design(const DesignProblem& problem, const DesignPoint& point, int threads, bool maps) {
    DesignReport r;
    r.point = point;
    r.geometry = problem.geometry_at(point);
    RdwSettings s = rdw_settings(problem, threads);
    s.step = problem.final_step;
    s.per_mode = true;
    s.shades = maps;
    r.rdw = regular_dextrous_workspace(Mechanism(r.geometry), s);
    return r;
}

SearchResult search(const DesignProblem& problem, const SearchSettings& settings) {
    problem.validate();
    settings.validate();
    SearchResult result;
    result.budget = settings.budget;
    const std::vector<int> free = problem.free_variables();
    DesignPoint best = problem.centre();
    result.global_algorithm = "GN_CRS2_LM";
    result.local_algorithm = free.size() >= 2 ? "LN_BOBYQA" : "LN_COBYLA";  // BOBYQA needs two variables
    if (!free.empty()) {
        nlopt::srand(settings.seed);
        // Coarse to fine: the global stage on the coarse grid, then the local method
        // from the best point so far on the local grid, and again on grids twice and
        // four times as fine with half and a quarter of the initial step: the radius
        // only resolves differences of about a grid step. Evaluations a stage leaves
        // unused go to the next.
        const nlopt::algorithm local = free.size() >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA;
        const auto finer = [](int grid, int times) { return std::min(PositionGrid::kMaxGridSize, times * (grid - 1) + 1); };
        struct Plan {
            const char* name;
            nlopt::algorithm algorithm;
            int grid;
            double step;  // initial step of the local method, in ranges
            double end;   // the stage stops when the log reaches this share of the budget
        };
        const double g = settings.global_share, rest = 1.0 - g;
        const Plan plans[] = {{"global", nlopt::GN_CRS2_LM, settings.global_grid, 0.0, g},
                              {"local", local, settings.local_grid, 0.1, g + 0.4 * rest},
                              {"refine", local, finer(settings.local_grid, 2), 0.05, g + 0.7 * rest},
                              {"polish", local, finer(settings.local_grid, 4), 0.025, 1.0}};
        for (const Plan& plan : plans) {
            const int end = plan.end >= 1.0 ? settings.budget : static_cast<int>(std::lround(plan.end * settings.budget));
            const int evaluations = end - static_cast<int>(result.evaluations.size());
            StageReport report;
            report.name = plan.name;
            report.grid = plan.grid;
            report.allotted = std::max(0, evaluations);
            if (evaluations > 0) {
                std::vector<double> x;
                for (int i : free) x.push_back(best[i]);
                Stage stage{problem, settings, free, plan.name, plan.grid, result.evaluations};
                report.stop = optimise(stage, plan.algorithm, x, evaluations, plan.step);
                report.evaluations = stage.calls;
                if (stage.best >= 0.0) {
                    best = stage.best_point;
                    report.best_radius = stage.best;
                    result.search_radius = stage.best;
                }
            }
            result.stages.push_back(report);
            if (settings.stage_end) settings.stage_end(result.stages.back());
        }
    }
    if (!settings.final_evaluations) {
        result.best.point = best;
        result.best.geometry = problem.geometry_at(best);
        result.paper.point = DesignProblem::paper_point();
        result.paper.geometry = problem.geometry_at(result.paper.point);
        return result;
    }
    result.best = evaluate_design(problem, best, settings.threads, settings.maps);
    result.paper = evaluate_design(problem, DesignProblem::paper_point(), settings.threads, settings.maps);
    result.grid_step = result.best.rdw.grid.step;
    return result;
}

}  // namespace vam::design
