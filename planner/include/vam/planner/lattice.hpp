#pragma once
// A resolution-complete lattice planner over (x, y, phi, mode): the optimality and
// feasibility baseline of the sampling-based planners (cost as in docs/conventions.md section 5).

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "vam/path/path.hpp"
#include "vam/path/settings.hpp"

namespace vam::planner {

struct LatticeOptions {
    double xy_resolution = 0.05;       ///< lattice spacing in x and y
    double phi_resolution_deg = 1.0;   ///< spacing in phi; 360 / it must be an integer
    /// Start and goal are joined to every lattice node within this many cells along
    /// each axis of their cell (1: the 8 corners of the cell; 2: 64 nodes).
    int connect_radius = 2;
    std::optional<ActuatingMode> start_mode;  ///< empty: any mode valid at the start
    std::optional<ActuatingMode> goal_mode;   ///< empty: any mode valid at the goal
    std::size_t max_expansions = 5'000'000;   ///< search budget (vertices examined)
    /// Memory budget of the search (its vertices, caches and queue, estimated from their
    /// counts), in megabytes; the search stops unsolved, saying so, when it is reached.
    double max_memory_mb = kDefaultMemoryBudgetMb;
    /// Wall-clock limit of the search in seconds (0: none); the search stops unsolved,
    /// saying so, when it is reached.
    double time_limit_s = 0.0;
    /// Set by another thread to stop the search unsolved (PlanRequest::cancel); null: none.
    std::shared_ptr<const std::atomic<bool>> cancel;

    void validate() const;  ///< throws vam::Error naming the field
};

struct LatticeResult {
    bool solved = false;
    ModePath path;       ///< start first, goal last; empty when not solved
    double cost = 0.0;   ///< path.cost(rho, settings.switch_cost) when solved
    std::string reason;  ///< why not solved
    std::size_t expanded = 0;       ///< vertices examined by A*
    std::size_t motion_checks = 0;  ///< motions checked (each for all candidate modes at once)
    std::size_t memory_bytes = 0;   ///< the search's memory estimate when it ended (largest stage)
    /// The lattice that produced the result (of the last stage tried when not solved).
    double xy_resolution = 0.0;
    double phi_resolution_deg = 0.0;
    double time_to_first_s = -1.0;  ///< plan_lattice_coarse_to_fine: when the first stage solved
    /// plan_lattice_coarse_to_fine: one line per stage tried ("0.2 / 4 deg: solved, cost 9.1").
    std::string stages;
};

/// A* (Boost.Graph, astar_search_no_init on an implicit graph) over the lattice nodes
/// x = lo.x + i h, y = lo.y + j h, phi = k h_phi of the reachable box, each in every
/// mode valid there under the planning thresholds. Edges: motions to the 26
/// neighbours in (x, y, phi) in the same mode (checked at settings.check_step, as
/// ModeMotionValidator does), switches to the other modes valid at the node (cost
/// switch_cost), the start and goal joined to nearby nodes (connect_radius) by checked
/// motions, and start joined to goal directly when that motion is valid. Heuristic:
/// metric distance to the goal (+ switch_cost when the goal mode is fixed and
/// differs), consistent, so the result is optimal on the lattice. Nodes and motions
/// are evaluated lazily when A* reaches them and cached (one motion check serves all
/// eight modes). Collinear lattice steps in one mode are merged into one motion.
/// Throws vam::Error for invalid settings, options or a non-finite pose.
LatticeResult plan_lattice(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                           const LatticeOptions& options = {});

/// Anytime coarse to fine: plan_lattice at 4, 2 and 1 times the options' spacing (in x,
/// y and phi together; a stage whose phi spacing does not divide 360 is skipped), all
/// within options.time_limit_s and each within options.max_memory_mb, keeping the
/// cheapest solution. A stage that runs out of time, memory or expansions ends the
/// schedule (a finer one would too); one that proves its lattice has no path does not
/// (a finer lattice may pass where a coarse one cannot). The result is optimal on the
/// finest lattice that completed; xy_resolution and phi_resolution_deg say which.
LatticeResult plan_lattice_coarse_to_fine(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                                          const LatticeOptions& options = {});

}  // namespace vam::planner
