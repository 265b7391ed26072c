// Plan a motion through the library: a start and a goal that no single actuating mode
// serves, solved by switching modes on the way (docs/conventions.md section 5).

#include <cstdio>
#include <exception>


#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"

int main() {
    using namespace vam;
    vam::planner::set_log_level(vam::planner::LogLevel::Warn);
    try {
        planner::PlanRequest request;
        request.start = Pose{4.2, 0.25, deg_to_rad(10.0)};  // valid in modes {4, 7} only
        request.goal = Pose{7.65, 3.6, deg_to_rad(10.0)};   // valid in modes {3, 6} only
        request.iterations = 3000;  // a work budget: the same path on every run
        request.seed = 1;

        const vam::PlanResult result = planner::plan(request);
        if (result.status != vam::PlanStatus::Solved) {
            std::printf("no path within the budget\n");
            return 2;
        }
        std::printf("cost %.4f = length %.4f + %g x %d switch(es); min kappa_F^-1 %.3f, max psi %.1f deg\n",
                    result.cost, result.length, result.switch_cost, result.switches, result.min_inv_kappa,
                    result.max_psi_deg);
        for (const vam::Waypoint& w : result.path.waypoints) {
            std::printf("  x %.4f  y %.4f  phi %7.3f deg  mode %d %s\n", w.pose.x, w.pose.y, rad_to_deg(w.pose.phi),
                        w.mode.number(), w.mode.active_joints().c_str());
        }
        return result.switches >= 1 ? 0 : 1;
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return e.kind() == Error::Kind::InvalidInput ? 3 : 1;
    }
}
