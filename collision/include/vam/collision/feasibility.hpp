#pragma once
// Physical feasibility of poses and motions (docs/conventions.md section 7): reachable, within the
// joint limits and collision-free. The collision model (the bodies, the obstacles on
// their layers, the pairs to test) is built once from a Mechanism and a Scene and is
// immutable; every check is a const call, so one model serves every checker and
// thread. Kinematics itself (inverse_kinematics.hpp) knows nothing of obstacles.

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/collision/joint_limit_checks.hpp"
#include "vam/collision/scene.hpp"

namespace vam {

/// The bodies of docs/conventions.md section 7: proximal link i (capsule about A_iB_i), distal link i
/// (capsule about B_iC_i), the platform (triangle C1C2C3 grown by platform_radius).
struct Body {
    enum class Kind { Proximal, Distal, Platform };
    Kind kind = Kind::Platform;
    int leg = 0;               ///< 0-based; unused for the platform
    std::string name() const;  ///< "proximal link 2", "distal link 1", "platform"
};

/// The closest pair of one kind (body-obstacle or body-body) at a pose.
struct Proximity {
    /// Distance between the grown bodies (capsules, grown platform, filled obstacle);
    /// negative when they overlap; +infinity when there is no such pair.
    double distance = std::numeric_limits<double>::infinity();
    Body body;
    int obstacle = -1;  ///< 0-based obstacle index, or -1 when `other` is a body
    Body other;
    /// e.g. "distal link 2 and obstacle 3 are 0.04 apart (clearance 0.05)".
    std::string describe(double clearance) const;
};

struct FeasibilityReport {
    bool reachable = false;
    bool within_limits = false;   ///< reachable and every joint inside its limit
    bool collision_free = false;  ///< reachable and every distance > clearance
    Reachability reach;
    std::optional<LimitViolation> violation;  ///< the first joint outside its limit
    Proximity obstacle;    ///< nearest body-obstacle pair
    Proximity self;        ///< nearest pair of bodies checked for self-interference
    double distance = std::numeric_limits<double>::infinity();  ///< min of the two
    /// Why the pose is infeasible (empty when feasible): the unreachable leg, the joint
    /// and its angle, or the two bodies / body and obstacle and their distance.
    std::string cause;

    bool feasible() const { return reachable && within_limits && collision_free; }
};

/// Conservative certificate of a motion (the pose path of interpolate(a, b, t)).
struct MotionFeasibility {
    bool feasible = false;
    double certified = 0.0;  ///< every t in [0, certified] is feasible (0 when a is not)
    int checks = 0;          ///< poses evaluated
    /// Rejected with a pose of the motion found infeasible (unreachable, a joint
    /// outside its limit, a body within the clearance): at a check, or within 1e-3 in
    /// t after the walk stalled. Then the motion is infeasible whatever checks it.
    /// False when accepted, or rejected for a step that became too small without such
    /// a pose (a motion grazing a constraint, which a finer walk might still certify).
    bool blocked = false;
};

class Feasibility {
public:
    /// `scene` may be null: then only the joint limits apply. Validates the scene.
    Feasibility(const Mechanism& mechanism, std::shared_ptr<const Scene> scene);

    /// Anything to check: joint limits or a scene.
    bool active() const noexcept;
    const Mechanism& mechanism() const noexcept;
    const Scene* scene() const noexcept;  ///< null without a scene

    FeasibilityReport check(const Pose& pose) const;
    FeasibilityReport check(const Posture& posture) const;  ///< a reachable posture
    /// Fast path of check(): within the limits and collision-free. Allocates nothing
    /// below the R-tree threshold of obstacles.
    bool feasible(const Posture& posture) const;
    bool within_limits(const Posture& posture) const;
    bool collision_free(const Posture& posture) const;

    /// Conservative motion check. Walks t from 0 to 1: at each checked pose the
    /// smallest slack (distance - clearance to obstacles; half of it between two
    /// bodies, which both move; the angular margin to every joint limit) bounds how far
    /// t may advance: no point of any body moves farther, and no joint turns farther,
    /// than its slack before the next check (the bounds are in docs/planner.md).
    /// A motion is accepted only when the walk reaches t = 1.
    MotionFeasibility check_motion(const Pose& a, const Pose& b) const;

    struct Model;

private:
    std::shared_ptr<const Model> model_;
};

}  // namespace vam
