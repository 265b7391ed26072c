#pragma once
// The planning state space: SE(2) poses plus a discrete actuating mode, with the
// path metric (docs/conventions.md section 5), and the accessors every planner in the project uses.

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam::planner {

/// Compound space: subspace 0 is an SE2StateSpace (x, y, yaw = phi in radians) with
/// position bounds from Mechanism::reachable_box(); subspace 1 holds the actuating mode
/// number 1..8 (a DiscreteStateSpace with bounds 1..8, whose interpolation is
/// overridden so a motion never invents intermediate modes: the mode is the start's
/// for t < 1 and the goal's at t = 1).
/// distance() = sqrt(dx^2 + dy^2 + (rho dphi)^2), plus 0 for the mode (a switch has no
/// length; its cost comes from the optimisation objective). Both subspaces measure
/// with the same metric (the pose subspace overrides SE2's |dp| + 0.5 |dphi|, the
/// mode subspace has weight 0 and distance 0), so whatever OMPL code asks a subspace
/// or the whole space sees the path metric. getMaximumExtent() is the metric's
/// diameter of the bounds, validSegmentCount() uses the metric, the default sampler
/// is uniform in pose and mode, and the default projection is (x, y).
class ModeStateSpace : public ompl::base::CompoundStateSpace {
public:
    /// Throws vam::Error if the mechanism's reachable box is degenerate.
    explicit ModeStateSpace(const Mechanism& mechanism);

    double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
    /// Pose: straight line in (x, y), shortest arc in phi (vam::interpolate, wrapped to
    /// [-pi, pi) strictly between the ends); t <= 0 and t >= 1 copy the end bit for bit.
    void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                     ompl::base::State* state) const override;
    double getMaximumExtent() const override;
    unsigned int validSegmentCount(const ompl::base::State* a, const ompl::base::State* b) const override;
    ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
    void registerProjections() override;

    double rho() const noexcept { return rho_; }
    /// The position bounds (the mechanism's reachable box).
    const Box2& bounds() const noexcept { return box_; }

    static Pose pose(const ompl::base::State* state);
    static ActuatingMode mode(const ompl::base::State* state);
    /// Stores the pose bit for bit; phi outside [-pi, pi] is wrapped into [-pi, pi).
    /// Throws vam::Error for a non-finite pose.
    static void set(ompl::base::State* state, const Pose& pose, ActuatingMode mode);

private:
    double rho_;
    Box2 box_;
};

}  // namespace vam::planner
