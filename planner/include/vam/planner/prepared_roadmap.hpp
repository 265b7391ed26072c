#pragma once
// A prepared roadmap: the mode-switching roadmap of the whole workspace, built once for
// a mechanism, thresholds, margins and scene, saved to a file, and queried many times
// (docs/conventions.md section 13; the file format is in docs/planner.md).
//
// Vertices are (pose, actuating mode) pairs: one per mode valid at a sampled pose.
// Motion edges join the same mode at nearby poses where the motion check of a plan
// passes (motion_valid_modes under the planning thresholds, docs/conventions.md
// section 5); switch edges join the modes of one pose. A query joins start and goal by
// certified motions, searches (A*, cost = length + switch_cost x switches), and
// finishes the path exactly as plan() does: simplified, re-checked, measured.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"
#include "vam/path/plan_result.hpp"
#include "vam/path/settings.hpp"
#include "vam/planner/planner.hpp"

namespace vam::planner {

/// What a build did so far (also the progress report).
struct RoadmapStats {
    std::size_t samples = 0;       ///< poses drawn, valid or not
    std::size_t poses = 0;         ///< poses kept (valid in some mode)
    std::size_t nodes = 0;         ///< (pose, mode) vertices
    std::size_t motion_edges = 0;  ///< (pose, pose, mode) motions, each usable both ways
    std::size_t switch_edges = 0;  ///< unordered pairs of modes at one pose
    double build_time_s = 0.0;   ///< 0 for a loaded roadmap (the file holds no clock reading)
    double memory_mb = 0.0;        ///< the roadmap's own estimate
    bool memory_limited = false;   ///< the build stopped at its memory budget
    std::uint32_t repairs = 0;     ///< scene repairs since the build (PreparedRoadmap::repaired)
};

/// What a scene repair re-checked and dropped (PreparedRoadmap::repaired).
struct RoadmapRepair {
    std::size_t obstacles_added = 0, obstacles_removed = 0;
    /// A scene value other than the obstacles changed (radii, clearance, layers,
    /// self-interference) or the roadmap had no scene: every pose and motion was re-checked.
    bool full = false;
    /// Poses tested against the changed obstacles (every pose when any was added) and
    /// those dropped: valid in no mode any more (all of a pose's modes go together).
    std::size_t poses_checked = 0, poses_dropped = 0;
    std::size_t nodes_dropped = 0;                     ///< (pose, mode) vertices no longer valid
    std::size_t edges_checked = 0;  ///< stored motions (pose pairs, both ends kept) re-checked
    std::size_t motion_edges_dropped = 0;  ///< (pose, pose, mode) motions no longer valid
    double time_s = 0.0;
};

struct RoadmapBuildOptions {
    /// Poses to draw (valid or not); when positive no clock is consulted and the
    /// roadmap depends on the seed alone. 0: draw for time_limit_s seconds.
    std::size_t samples = 0;
    double time_limit_s = 10.0;
    std::uint32_t seed = 1;  ///< of the pose sequence; >= 1
    /// Nearest poses each new pose is joined to (also, at a query, to start and goal).
    int neighbours = 15;
    /// The build stops once the roadmap's estimate would exceed this, in MB.
    double max_memory_mb = kDefaultMemoryBudgetMb;
    /// Called about every progress_interval_s seconds while building, and at the end.
    std::function<void(const RoadmapStats&)> progress;
    double progress_interval_s = 2.0;

    void validate() const;  ///< throws vam::Error naming the field
};

class PreparedRoadmap {
public:
    /// Samples the reachable box and the full phi range with a seeded uniform
    /// sequence, keeps poses valid in some mode under the planning thresholds, joins
    /// each to its nearest kept poses in every mode where the motion check passes.
    /// Throws vam::Error(InvalidInput) for invalid settings or options. The settings'
    /// switch cost is not part of the roadmap (each query gives its own). A roadmap
    /// serves every mode without a payload wrench, at the default torque margin (its
    /// file records none of them): settings restricted to some modes, with a payload
    /// wrench or with another torque margin, are invalid input naming them.
    static PreparedRoadmap build(const PlanningSettings& settings, const RoadmapBuildOptions& options = {});

    /// A request for this roadmap: its settings (switch cost: the default), to be given
    /// the query (start, goal, modes at the ends, seed) and a switch cost.
    PlanRequest request() const;

    /// Plans `request` on the roadmap; the result has the shape of plan()'s, with
    /// planner "roadmap". The request's settings must be the roadmap's but for the
    /// switch cost (start from request(); for another scene, plan on repaired()):
    /// otherwise vam::Error(InvalidInput) naming the difference, as difference() does.
    /// The planner's own choices (planner, planner_params, an objective other than
    /// length, along) are invalid input naming the field; the budget fields
    /// (time_limit_s, iterations, max_memory_mb) are not used: a query's work is bounded
    /// by the roadmap. Throws as plan() does for a bad start or goal; NoPath when the
    /// roadmap joins none. Thread-safe: queries on one roadmap may run at once (all
    /// scratch is local).
    PlanResult plan(const PlanRequest& request) const;
    /// plan() of `query` on the roadmap's own settings with `switch_cost`.
    PlanResult plan(const PlanQuery& query, double switch_cost = PlanningSettings{}.switch_cost) const;

    /// The settings it was built for (switch cost: the default).
    const PlanningSettings& settings() const;
    const RoadmapStats& stats() const;
    std::uint32_t seed() const;
    int neighbours() const;

    /// Empty when `settings` are those the roadmap was built for (geometry, index,
    /// thresholds, margins, the torque margin among them, check step, scene; not the
    /// switch cost); else the first difference, naming it, e.g. "min_inv_kappa: the
    /// roadmap was built for 0.15, not 0.2".
    std::string difference(const PlanningSettings& settings) const;

    /// This roadmap for `settings`, which may differ from its own in the scene alone
    /// (else vam::Error(InvalidInput) naming the difference, as difference() does).
    /// Only what the changed obstacles can touch is re-checked: every pose and stored
    /// motion against a collision model of the added obstacles alone (the motions by
    /// Feasibility::check_motion's walk, which takes two checks far from them), and a
    /// motion that only grazes one by the new scene's full walk; what fails is dropped.
    /// The result equals the roadmap re-checked from scratch in the new scene
    /// (docs/planner.md). A removed obstacle re-checks nothing (it only frees motions;
    /// those the build dropped are not recovered). Any other scene change re-checks the
    /// feasibility of everything. The result's settings carry the new scene, its
    /// stats().repairs one more (the file records it), and `report`, when given, the counts.
    PreparedRoadmap repaired(const PlanningSettings& settings, RoadmapRepair* report = nullptr) const;

    /// The file format of docs/planner.md, as bytes. To write it to a file, use the one
    /// output writer every front end shares, vam::io::write_file_atomically (a
    /// temporary beside the file renamed into place; a symlink written through, a
    /// device or FIFO written in place, the file's permissions kept).
    std::string to_bytes() const;
    /// Reads to_bytes()'s format. Every defect is vam::Error(InvalidInput) whose field
    /// is `source` and whose reason names the cause ("truncated: ...", "checksum
    /// mismatch ...", "format version 1, this program reads 2", ...).
    static PreparedRoadmap from_bytes(const std::string& bytes, const std::string& source = "roadmap");
    /// Reads and validates a file (from_bytes with the path as source).
    static PreparedRoadmap load(const std::string& path);

    struct Data;

private:
    explicit PreparedRoadmap(std::shared_ptr<const Data> data);
    std::shared_ptr<const Data> data_;
};

/// The format version this program reads and writes (2: the XXH3-64 checksum; 1 had
/// FNV-1a-64, and is refused naming both versions).
constexpr std::uint32_t kRoadmapFormatVersion = 2;

/// The checksum a roadmap file ends with, of the `size` bytes before it (XXH3-64, seed 0;
/// docs/planner.md, "Prepared roadmaps: the file"): for tools that write or mend files.
std::uint64_t roadmap_checksum(const char* data, std::size_t size);

}  // namespace vam::planner
