#pragma once
// Forward kinematics: the poses that give a reading of the three actuated joints, in
// every actuating mode and under both drive models, and the tracking of one pose
// along a stream of readings (docs/forward-kinematics.md).
//
// Each leg's reading puts its platform joint C_i on a known circle, so the direct
// problem is that of a 3-RPR mechanism with fixed leg lengths: a trigonometric
// polynomial of degree three in phi (six roots at most), solved exactly, each root
// polished by Newton on the three circle equations and kept only when the inverse
// kinematics, in the working mode it belongs to, gives the reading back.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam {

/// The three actuated joints of an actuating mode, radians, as actuated_joints() gives
/// them: alpha_i for an alpha-driven leg; for a delta-driven leg the elbow angle under
/// the relative drive, the absolute direction theta_i of B_iC_i under the
/// parallelogram drive. A multiple of 2 pi may be added to any of them.
struct Reading {
    ActuatingMode mode;
    std::array<double, 3> q{};

    /// Throws vam::Error naming "q1", "q2" or "q3" for a value that is not finite.
    void validate() const;
    /// Validates both: "mode" unless 1 <= mode_number <= 8 (Table 1), then q.
    static Reading from(int mode_number, const std::array<double, 3>& q);
};

struct ForwardOptions {
    /// Largest |actuated joint by the inverse kinematics - reading| (radians, modulo
    /// 2 pi) of a solution; a pose that misses it is never returned.
    double tolerance = 1e-9;
    /// Solutions closer than merge_distance * rho (path metric) are one solution.
    double merge_distance = 1e-9;
    /// A reading is near a forward singularity when a solution's parallel-singularity
    /// measure (SingularityReport::parallel) is below this, or two roots merged.
    double singularity_threshold = 1e-2;
    /// Which kappa_F^-1 each solution reports.
    IndexOptions index;
    /// Keep only the solutions in this working mode (all when empty).
    std::optional<WorkingMode> working_mode;

    void validate() const;  ///< throws vam::Error naming the field
};

/// One pose that gives the reading.
struct ForwardSolution {
    Pose pose;
    WorkingMode working_mode;  ///< the elbow branches in which the IK gives the reading back
    double inv_kappa = 0.0;    ///< kappa_F^-1 in the reading's mode and this working mode (Eq. 9)
    double psi_deg = 90.0;     ///< transmission angle psi, degrees (Eq. 14)
    /// SingularityReport::parallel: |det A| / prod_i |A_i| in [0, 1], 0 at a forward
    /// (parallel) singularity.
    double parallel_singularity = 0.0;
    /// max_i |actuated joint by the IK - q_i|, radians: at most ForwardOptions::tolerance.
    double residual = 0.0;
};

/// At most six solutions, in increasing phi in (-pi, pi]; allocates nothing.
class ForwardSolutions {
public:
    static constexpr std::size_t kMaxSolutions = 6;
    std::size_t size() const noexcept { return size_; }
    bool empty() const noexcept { return size_ == 0; }
    const ForwardSolution& operator[](std::size_t i) const noexcept { return items_[i]; }
    const ForwardSolution* begin() const noexcept { return items_.data(); }
    const ForwardSolution* end() const noexcept { return items_.data() + size_; }
    /// Adds a solution; a seventh is dropped (a reading has at most six).
    void push_back(const ForwardSolution& s) noexcept {
        if (size_ < kMaxSolutions) items_[size_++] = s;
    }

private:
    std::array<ForwardSolution, kMaxSolutions> items_{};
    std::size_t size_ = 0;
};

/// Every solution of one reading, and how near the reading is to a forward singularity.
/// A reading with no solution is no error: `solutions` is empty.
struct ForwardResult {
    ForwardSolutions solutions;
    /// Some solution's parallel_singularity is below the threshold, or two roots of the
    /// polynomial fell on one pose (a double root: two assembly modes merged).
    bool near_singularity = false;
    /// The smallest parallel_singularity of the solutions (1 when there are none).
    double min_parallel_singularity = 1.0;
    /// The smallest path-metric distance between two solutions (infinity below two).
    double min_separation = std::numeric_limits<double>::infinity();
    /// Roots of the polynomial that fell on a pose already found (double roots).
    int merged_roots = 0;
    /// The circles admit a continuum of poses (the polynomial vanishes identically: an
    /// architecture singularity); no solution is listed.
    bool degenerate = false;
};

/// The poses of the mechanism that give `reading` (docs/forward-kinematics.md). Throws
/// vam::Error for a bad reading or options. Thread-safe; allocates nothing.
ForwardResult forward_kinematics(const Mechanism& mechanism, const Reading& reading,
                                 const ForwardOptions& options = {});
ForwardResult forward_kinematics(const Mechanism& mechanism, ActuatingMode mode, const std::array<double, 3>& q,
                                 const ForwardOptions& options = {});

/// The solutions of many readings, flattened: those of reading k are
/// solutions[offsets[k]] .. solutions[offsets[k + 1] - 1], in the order of
/// forward_kinematics(); `near_singularity[k]` is that reading's flag.
struct ForwardBatch {
    std::vector<ForwardSolution> solutions;
    std::vector<std::size_t> offsets;
    std::vector<std::uint8_t> near_singularity;
};
/// Every reading is validated first (vam::Error naming "readings[k].q2", k from 0).
/// `threads` as ParallelOptions::threads.
ForwardBatch forward_kinematics(const Mechanism& mechanism, const std::vector<Reading>& readings,
                                const ForwardOptions& options = {}, int threads = 1);

/// The fields of a solution at a pose in a working mode: its indices in the reading's
/// mode and its residual against the reading. Empty when the pose is not reachable.
std::optional<ForwardSolution> forward_solution(const Mechanism& mechanism, const Reading& reading, const Pose& pose,
                                                const WorkingMode& working_mode, const IndexOptions& index = {});

// ---- Tracking ------------------------------------------------------------------------

struct TrackingOptions {
    /// The nearest solution farther than this from the previous pose (path metric) is
    /// "no nearby solution"; 0 selects rho / 4.
    double max_step = 0.0;
    /// Ambiguous when the second-nearest solution is within ambiguity_ratio times the
    /// nearest one's distance from the previous pose (a forward singularity near).
    double ambiguity_ratio = 3.0;
    /// The start pose must lie within this (path metric) of a solution of the first
    /// reading; 0 selects 1e-6 rho. Tracking starts from that solution.
    double start_tolerance = 0.0;
    /// Tolerance, merge distance and singularity threshold of the full solves.
    ForwardOptions forward;

    void validate() const;  ///< throws vam::Error naming the field
};

enum class TrackStatus {
    Ok,
    Ambiguous,         ///< two solutions near the previous pose: a forward singularity crossed
    NoNearbySolution,  ///< no solution within max_step of the previous pose
};
std::string to_string(TrackStatus status);

/// The pose of one row of a tracking.
struct TrackedPose {
    Pose pose;
    WorkingMode working_mode;
    double step = 0.0;  ///< path-metric distance from the previous row's pose
};

/// Follows one assembly mode along a stream of readings (the actuating mode may change
/// between readings, as across a switch): each reading's pose is its solution nearest
/// the previous pose, refused when ambiguous or too far (docs/forward-kinematics.md).
/// A Newton step from the previous pose, certified unique, answers most readings; the
/// full solve answers the rest.
class ForwardTracker {
public:
    /// Throws vam::Error naming "start" unless `start` lies within start_tolerance of a
    /// solution of `first` (one, unambiguously), the option's name for bad options and
    /// "q1".."q3" for a bad reading.
    ForwardTracker(const Mechanism& mechanism, const Pose& start, const Reading& first,
                   const TrackingOptions& options = {});

    /// Moves to the solution of `reading` continuous with the current pose; on a
    /// refusal the tracker stays where it was. Throws vam::Error for a bad reading.
    TrackStatus update(const Reading& reading);

    const TrackedPose& current() const noexcept { return current_; }
    /// Why the last update() refused, e.g. "the nearest solution is 0.9 away (at most 0.72)".
    const std::string& message() const noexcept { return message_; }
    /// How many updates the Newton step answered (the rest took the full solve).
    std::size_t fast_steps() const noexcept { return fast_steps_; }
    std::size_t full_solves() const noexcept { return full_solves_; }

private:
    bool newton_step(const Reading& reading);
    TrackStatus full_step(const Reading& reading);

    Mechanism mechanism_;
    TrackingOptions options_;
    double rho_, max_step_;
    std::array<double, 3> platform_norm_{};  ///< |c_i|
    TrackedPose current_;
    std::string message_;
    std::size_t fast_steps_ = 0, full_solves_ = 0;
};

/// The result of tracking a whole stream.
struct TrackingResult {
    std::vector<TrackedPose> poses;  ///< one per reading answered, the first reading's included
    TrackStatus status = TrackStatus::Ok;
    std::size_t failed_row = 0;  ///< 0-based index of the refused reading (when status != Ok)
    std::string message;         ///< e.g. "row 12 (1-based): ambiguous: ..."
};
/// Tracks `readings` from `start` (which must reproduce readings[0]); stops at the first
/// refused reading. Throws vam::Error for bad input (field "readings[k].q2", "start").
TrackingResult track_forward(const Mechanism& mechanism, const Pose& start, const std::vector<Reading>& readings,
                             const TrackingOptions& options = {});

}  // namespace vam
