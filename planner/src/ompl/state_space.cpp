#include "vam/planner/state_space.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include "vam/base/error.hpp"
#include "vam/path/angle.hpp"

namespace ob = ompl::base;

namespace vam::planner {
namespace {

using SE2State = ob::SE2StateSpace::StateType;
using ModeState = ob::DiscreteStateSpace::StateType;

const SE2State* pose_part(const ob::State* s) { return s->as<ob::CompoundState>()->as<SE2State>(0); }
SE2State* pose_part(ob::State* s) { return s->as<ob::CompoundState>()->as<SE2State>(0); }
const ModeState* mode_part(const ob::State* s) { return s->as<ob::CompoundState>()->as<ModeState>(1); }
ModeState* mode_part(ob::State* s) { return s->as<ob::CompoundState>()->as<ModeState>(1); }

Pose read_pose(const SE2State* s) { return Pose{s->getX(), s->getY(), s->getYaw()}; }
void write_pose(SE2State* s, const Pose& p) {
    s->setXY(p.x, p.y);
    s->setYaw(p.phi);
}

// Pose interpolation of docs/conventions.md section 5 with the ends returned bit for bit (a switch
// needs bit-identical poses, so t = 0 and t = 1 must not round).
Pose interpolate_pose(const Pose& a, const Pose& b, double t) {
    if (t <= 0.0) return a;
    if (t >= 1.0) return b;
    Pose p = interpolate(a, b, t);
    p.phi = wrap_angle(p.phi);
    return p;
}

// SE(2) measured with the path metric instead of OMPL's |dp| + 0.5 |dphi|.
class PoseSubspace : public ob::SE2StateSpace {
public:
    PoseSubspace(double rho, const Box2& box) : rho_(rho) {
        setName("VamPose" + getName());
        ob::RealVectorBounds bounds(2);
        bounds.setLow(0, box.lo.x());
        bounds.setLow(1, box.lo.y());
        bounds.setHigh(0, box.hi.x());
        bounds.setHigh(1, box.hi.y());
        setBounds(bounds);
    }
    double distance(const ob::State* a, const ob::State* b) const override {
        return pose_distance(read_pose(a->as<SE2State>()), read_pose(b->as<SE2State>()), rho_);
    }
    void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* out) const override {
        write_pose(out->as<SE2State>(),
                   interpolate_pose(read_pose(from->as<SE2State>()), read_pose(to->as<SE2State>()), t));
    }
    double getMaximumExtent() const override {
        const auto& b = getBounds();
        const double dx = b.high[0] - b.low[0], dy = b.high[1] - b.low[1];
        return std::sqrt(dx * dx + dy * dy + (rho_ * kPi) * (rho_ * kPi));
    }

private:
    double rho_;
};

// Modes 1..8. OMPL's DiscreteStateSpace rounds (1 -> 8 would pass through 2..7); a
// motion keeps its start mode until its very end (docs/conventions.md section 5: modes change only
// at a switch). A switch has no length, so the mode adds nothing to the distance.
class ModeSubspace : public ob::DiscreteStateSpace {
public:
    ModeSubspace() : ob::DiscreteStateSpace(1, 8) { setName("VamMode" + getName()); }
    double distance(const ob::State*, const ob::State*) const override { return 0.0; }
    void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* out) const override {
        out->as<ModeState>()->value = (t >= 1.0 ? to : from)->as<ModeState>()->value;
    }
};

// Uniform in the pose bounds and in the eight modes. Near/Gaussian samples keep the
// reference state's mode: a nearby state in another mode is reachable only by a
// switch at an identical pose, which such a sample would almost never be.
class ModeStateSampler : public ob::StateSampler {
public:
    explicit ModeStateSampler(const ModeStateSpace* space) : ob::StateSampler(space), space_(space) {}

    void sampleUniform(ob::State* state) override {
        const Box2& b = space_->bounds();
        const Pose p{rng_.uniformReal(b.lo.x(), b.hi.x()), rng_.uniformReal(b.lo.y(), b.hi.y()),
                     rng_.uniformReal(-kPi, kPi)};
        ModeStateSpace::set(state, p, ActuatingMode::from_number(rng_.uniformInt(1, 8)));
    }
    void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
        const Pose c = ModeStateSpace::pose(near);
        const double da = distance / space_->rho();
        place(state, near, Pose{rng_.uniformReal(c.x - distance, c.x + distance),
                                rng_.uniformReal(c.y - distance, c.y + distance),
                                rng_.uniformReal(c.phi - da, c.phi + da)});
    }
    void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
        const Pose c = ModeStateSpace::pose(mean);
        place(state, mean, Pose{rng_.gaussian(c.x, stdDev), rng_.gaussian(c.y, stdDev),
                                rng_.gaussian(c.phi, stdDev / space_->rho())});
    }

private:
    void place(ob::State* state, const ob::State* reference, Pose p) {
        const Box2& b = space_->bounds();
        p.x = std::clamp(p.x, b.lo.x(), b.hi.x());
        p.y = std::clamp(p.y, b.lo.y(), b.hi.y());
        ModeStateSpace::set(state, p, ModeStateSpace::mode(reference));
    }
    const ModeStateSpace* space_;
};

}  // namespace

ModeStateSpace::ModeStateSpace(const Mechanism& mechanism)
    : rho_(mechanism.characteristic_length()), box_(mechanism.reachable_box()) {
    for (int k = 0; k < 2; ++k) {
        require_finite("reachable_box.lo", box_.lo[k]);
        require_finite("reachable_box.hi", box_.hi[k]);
        if (!(box_.hi[k] > box_.lo[k]))
            throw_invalid("reachable_box", "the mechanism's reachable box is empty");
    }
    if (!(rho_ > 0.0) || !std::isfinite(rho_))
        throw_invalid("mechanism.characteristic_length", "must be positive and finite");
    setName("VamMode" + getName());
    addSubspace(std::make_shared<PoseSubspace>(rho_, box_), 1.0);
    addSubspace(std::make_shared<ModeSubspace>(), 0.0);
    lock();
}

double ModeStateSpace::distance(const ob::State* a, const ob::State* b) const {
    return pose_distance(read_pose(pose_part(a)), read_pose(pose_part(b)), rho_);
}

void ModeStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const {
    write_pose(pose_part(state), interpolate_pose(read_pose(pose_part(from)), read_pose(pose_part(to)), t));
    mode_part(state)->value = (t >= 1.0 ? mode_part(to) : mode_part(from))->value;
}

double ModeStateSpace::getMaximumExtent() const {
    return components_[0]->getMaximumExtent();
}

unsigned int ModeStateSpace::validSegmentCount(const ob::State* a, const ob::State* b) const {
    // StateSpace's rule (ceil(d / longest segment)) with this space's metric; the
    // compound default takes the maximum over subspaces, whose metrics differ.
    return ob::StateSpace::validSegmentCount(a, b);
}

ob::StateSamplerPtr ModeStateSpace::allocDefaultStateSampler() const {
    return std::make_shared<ModeStateSampler>(this);
}

void ModeStateSpace::registerProjections() {
    // (x, y) through SE2's own default projection, for KPIECE, ProjEST and friends.
    registerDefaultProjection(std::make_shared<ob::SubspaceProjectionEvaluator>(this, 0));
}

Pose ModeStateSpace::pose(const ob::State* state) { return read_pose(pose_part(state)); }

ActuatingMode ModeStateSpace::mode(const ob::State* state) {
    return ActuatingMode::from_number(mode_part(state)->value);
}

void ModeStateSpace::set(ob::State* state, const Pose& pose, ActuatingMode mode) {
    require_finite("pose.x", pose.x);
    require_finite("pose.y", pose.y);
    require_finite("pose.phi", pose.phi);
    write_pose(pose_part(state), Pose{pose.x, pose.y, wrap_angle(pose.phi)});
    mode_part(state)->value = mode.number();
}

}  // namespace vam::planner
