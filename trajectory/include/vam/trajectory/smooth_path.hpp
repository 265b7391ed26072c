#pragma once
// Geometric smoothing of a same-mode run of a planned path (docs/conventions.md section 8): the polyline's
// corners replaced by quintic Bezier blends in the metric space u = (x, y, rho phi), each
// as large as the curve validator accepts, so that the mechanism need not stop there.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"
#include "vam/trajectory/curve_validator.hpp"

namespace vam {

/// A curve u(s), s in [0, length()], made of straight pieces and corner blends, joined
/// with a continuous unit tangent and zero curvature at every junction (C2 in s), so that
/// the actuated joints q(s) = IK(u(s)) have continuous q' and q''.
///
/// Corner blend at C between unit directions e_in, e_out, of size d: the quintic Bezier
/// with control points C - d e_in, C - d/2 e_in, C, C, C + d/2 e_out, C + d e_out. Its first
/// three (and last three) control points are collinear and equally spaced, so it leaves
/// and joins the lines tangentially with zero curvature; it lies in the triangle of the
/// corner; its parameter runs over 2.5 d of s so that |du/ds| = 1 at both ends; its point
/// nearest C is at most (7/32) d |e_out - e_in| from C.
class SmoothCurve {
public:
    struct Piece {
        bool blend = false;
        std::array<Eigen::Vector3d, 6> b;  ///< line: b[0] + sigma (b[1] - b[0]) / len; blend: control points
        double s0 = 0.0;                   ///< where the piece starts on s
        double len = 0.0;                  ///< its extent in s
    };

    SmoothCurve(ActuatingMode mode, const Pose& start, const Pose& end, std::vector<Piece> pieces, double rho);

    ActuatingMode mode() const noexcept { return mode_; }
    double length() const noexcept { return length_; }  ///< extent of s (not the metric length)
    /// The pose at s; exactly the start pose at s <= 0 and the end pose at s >= length().
    Pose pose(double s) const;
    /// d pose / ds and d^2 pose / ds^2 (x, y, phi) at s.
    void derivatives(double s, Eigen::Vector3d& d1, Eigen::Vector3d& d2) const;
    /// s values at which to check the curve: both ends, every junction, spacing <= `step`
    /// in the path metric.
    std::vector<double> check_points(double step) const;
    /// Junctions of the pieces (including 0 and length()), for grids that must resolve each piece.
    std::vector<double> junctions() const;
    const std::vector<Piece>& pieces() const noexcept { return pieces_; }

private:
    std::size_t piece_at(double s) const;
    Eigen::Vector3d point(std::size_t k, double s) const;

    ActuatingMode mode_;
    Pose start_, end_;
    std::vector<Piece> pieces_;
    double rho_;
    double length_ = 0.0;
};

/// The curve checked by `validator` at its step: the first check point by pose_valid(), each
/// next by step_valid() from its predecessor; `visit` sees every accepted sample. Returns
/// the first sample that fails, or nothing when the whole curve is valid.
std::optional<Pose> first_invalid_sample(const CurveValidator& validator, const SmoothCurve& curve,
                                         const std::function<void(const Pose&)>& visit = {});

/// Why the timed path comes to rest at an interior pose of a run.
enum class StopReason {
    Requested,  ///< blends were switched off (options.blend == 0)
    Reversal,   ///< the path turns back on itself (a turn above 170 degrees in the metric space)
    Fallback,   ///< no blend of any size down to 2^-20 of the largest was valid
    Faster,     ///< under a jerk limit, stopping at the corners of this piece is faster than its blends
};
const char* to_string(StopReason reason);

struct SmoothRun {
    std::vector<SmoothCurve> curves;  ///< timed rest to rest, back to back
    std::vector<StopReason> stops;    ///< between curves k and k + 1
    std::vector<std::size_t> segments;  ///< how many segments of the cleaned polyline each curve spans
    std::vector<int> shrunk_in;         ///< how many of each curve's blends are shrunk
    int blends = 0;                   ///< corners blended
    int shrunk = 0;                   ///< of which smaller than their geometric bound
};

/// Smooths the run `poses` (consecutive waypoints in `mode`; duplicates, collinear interior
/// points and interior points within 1e-4 in the metric of a neighbour are removed here). `max_deviation`: empty: blends as large as the segments
/// allow (half of a segment shared by two corners, all of one at the run's end) and the
/// validator accepts, shrunk by halving and then bisection; 0: no blend (a stop at every
/// corner); D > 0: additionally each blend passes within D of its corner in the metric.
/// Each blend is checked by `validator` at its step; straight pieces are not (the caller
/// re-checks the whole curve).
SmoothRun smooth_run(const CurveValidator& validator, const std::vector<Pose>& poses, ActuatingMode mode,
                     const std::optional<double>& max_deviation);

}  // namespace vam
