#pragma once
// The design search of docs/conventions.md section 10: maximise the VAM's RDW radius over the free
// variables with NLopt, a global method (CRS2 with local mutation, seeded) on a coarse
// position grid, then a local one (BOBYQA; COBYLA for one variable) from the best
// point found on a finer grid, and again on grids twice and four times as fine, and
// the best point's radius on a grid of step <= final_step.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vam/design/problem.hpp"
#include "vam/design/rdw.hpp"

namespace vam::design {

struct Evaluation;
struct StageReport;

struct SearchSettings {
    std::uint32_t seed = 1;
    int budget = 300;          ///< evaluations in all, the final ones excluded
    double global_share = 0.6; ///< of the budget, for the global stage
    int global_grid = 101;     ///< position grid (nodes along the longer side) of each stage
    int local_grid = 201;      ///< the refining stages use 2 and 4 times as fine grids
    int threads = 2;
    bool maps = true;  ///< the final evaluations' map shades too (RdwResult::sweepable)
    /// Evaluate the best point and the paper's geometry at the final resolution; off,
    /// SearchResult::best and paper carry only their points (a quick search).
    bool final_evaluations = true;
    /// Called after every evaluation (stderr progress) with the evaluation count so far
    /// and the latest evaluation; may be empty.
    std::function<void(int evaluations, const Evaluation& latest)> progress;
    /// Called when a stage ends, with why it ended; may be empty.
    std::function<void(const StageReport& stage)> stage_end;

    void validate() const;  ///< throws vam::Error naming the field
};

/// One evaluation of the objective.
struct Evaluation {
    std::string stage;  ///< "global", "local", "refine", "polish"
    int grid = 0;       ///< position grid nodes along the longer side
    DesignPoint point{};
    double radius = 0.0;
    double best_radius = 0.0;  ///< the best of this stage so far, on this stage's grid
    /// The best radius of every evaluation so far, every stage and grid: never decreases.
    double best_overall = 0.0;
};

/// Why a stage of the search ended.
enum class StageStop {
    Budget,     ///< it used its share of the budget
    Converged,  ///< NLopt's step tolerance: steps below a thousandth of each range
    RoundOff,   ///< NLopt could make no progress for round-off
    Skipped,    ///< the stages before it used its share: it did not run
};

/// "its share of the budget was used", "converged: ...", ...: for the user.
const char* describe(StageStop stop) noexcept;
/// "budget", "converged", "round-off", "skipped": for the report.
const char* to_string(StageStop stop) noexcept;

/// One stage of the search, as it ran.
struct StageReport {
    std::string name;      ///< "global", "local", "refine", "polish"
    int grid = 0;          ///< position grid nodes along the longer side
    int allotted = 0;      ///< evaluations it could use (its share and what earlier stages left)
    int evaluations = 0;   ///< evaluations it used
    double best_radius = 0.0;  ///< its best, on its grid (0 when it did not run)
    StageStop stop = StageStop::Skipped;
};

/// A design evaluated at the final resolution: the VAM's disc and Table 3's row.
struct DesignReport {
    DesignPoint point{};
    Geometry geometry;
    RdwResult rdw;  ///< per_mode, and shades when asked
};

struct SearchResult {
    DesignReport best, paper;  ///< the best design, and the paper's geometry under the same limits
    std::vector<Evaluation> evaluations;
    std::vector<StageReport> stages;  ///< in the order they ran (none without a free variable)
    int budget = 0;                   ///< SearchSettings::budget
    /// The radius of `best` on the grid of the stage that found it, before the final
    /// evaluation (0 without a free variable).
    double search_radius = 0.0;
    /// Why the search ended before the budget, or "" when it used all of it.
    std::string early_stop() const;
    double grid_step = 0.0;  ///< of the final evaluations
    std::string global_algorithm, local_algorithm;
};

/// The RDW of a design at the final resolution (step <= problem.final_step).
DesignReport evaluate_design(const DesignProblem& problem, const DesignPoint& point, int threads = 2, bool maps = true);

/// Runs the search; deterministic for a seed (the thread count does not change it).
SearchResult search(const DesignProblem& problem, const SearchSettings& settings);

}  // namespace vam::design
