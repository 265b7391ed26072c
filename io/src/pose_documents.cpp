#include "vam/io/pose_documents.hpp"

#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/kinematics/joint_limits.hpp"
#include "vam/validity/workspace.hpp"

namespace vam::io {
namespace {

nlohmann::json point(const Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); }

nlohmann::json degrees(const std::array<double, 3>& a) {
    return nlohmann::json::array({rad_to_deg(a[0]), rad_to_deg(a[1]), rad_to_deg(a[2])});
}

}  // namespace

nlohmann::json indices_document(const ModeEvaluator& evaluator, const std::vector<Pose>& poses, int mode) {
    if (mode < 0 || mode > 8) throw_invalid("mode", "must be 1 to 8, or 0 for all eight, got " + std::to_string(mode));
    const bool feasibility = evaluator.feasibility() != nullptr;
    const int first = mode == 0 ? 1 : mode;
    const int last = mode == 0 ? 8 : mode;
    nlohmann::json reachable = nlohmann::json::array(), inv_kappa = nlohmann::json::array(),
                   psi = nlohmann::json::array(), valid = nlohmann::json::array(),
                   within_limits = nlohmann::json::array(), collision_free = nlohmann::json::array(),
                   posture = nlohmann::json::array(), alpha = nlohmann::json::array(),
                   delta = nlohmann::json::array();
    PoseEvaluation e;
    Posture p;
    for (const Pose& pose : poses) {
        // The same evaluation as a row of `vam indices` (apps/vam/cmd_indices.cpp).
        evaluator.evaluate(pose, e);
        reachable.push_back(e.reachable);
        if (feasibility) {
            within_limits.push_back(e.within_limits);
            collision_free.push_back(e.collision_free);
        }
        nlohmann::json k = nlohmann::json::array(), s = nlohmann::json::array(), v = nlohmann::json::array();
        for (int n = first; n <= last; ++n) {
            const ModeIndices& m = e.modes[static_cast<std::size_t>(n - 1)];
            k.push_back(m.inv_kappa);
            s.push_back(m.psi_deg());
            v.push_back(m.valid);
        }
        inv_kappa.push_back(mode == 0 ? k : k[0]);
        psi.push_back(mode == 0 ? s : s[0]);
        valid.push_back(mode == 0 ? v : v[0]);
        if (inverse_kinematics(evaluator.mechanism(), pose, p)) {
            const JointAngles q = joint_angles(evaluator.mechanism(), p);
            posture.push_back({{"b", {point(p.b[0]), point(p.b[1]), point(p.b[2])}},
                               {"c", {point(p.c[0]), point(p.c[1]), point(p.c[2])}}});
            alpha.push_back(degrees(q.alpha));
            delta.push_back(degrees(q.delta));
        } else {
            posture.push_back(nullptr);
            alpha.push_back(nullptr);
            delta.push_back(nullptr);
        }
    }
    nlohmann::json doc = {{"reachable", reachable}, {"inv_kappa", inv_kappa}, {"psi_deg", psi}, {"valid", valid},
                          {"posture", posture},     {"alpha_deg", alpha},     {"delta_deg", delta}};
    if (feasibility) {
        doc["within_limits"] = within_limits;
        doc["collision_free"] = collision_free;
    }
    return doc;
}

nlohmann::json valid_mode_map_document(const ModeEvaluator& evaluator, double phi, int grid) {
    const PositionGrid g = PositionGrid::covering(evaluator.mechanism().reachable_box(phi), grid);
    nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array(), rows = nlohmann::json::array();
    for (int ix = 0; ix < g.nx; ++ix) xs.push_back(g.node(ix, 0).x());
    for (int iy = 0; iy < g.ny; ++iy) {
        ys.push_back(g.node(0, iy).y());
        std::vector<int> row(static_cast<std::size_t>(g.nx));
        for (int ix = 0; ix < g.nx; ++ix) {
            const Vec2 n = g.node(ix, iy);
            row[static_cast<std::size_t>(ix)] = evaluator.valid_modes(Pose{n.x(), n.y(), phi}).size();
        }
        rows.push_back(std::move(row));
    }
    return {{"phi_deg", rad_to_deg(phi)}, {"x", xs}, {"y", ys}, {"valid_modes", rows}};
}

}  // namespace vam::io
