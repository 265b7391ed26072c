#pragma once
// Seeded search for a query that needs a switch: start and goal each valid in some
// mode under the planning thresholds, no mode valid at both.

#include <random>
#include <utility>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/path/settings.hpp"

namespace vam::test {

inline std::pair<Pose, Pose> find_switch_query(const PlanningSettings& settings, unsigned seed, double spread) {
    const ModeEvaluator ev(settings.mechanism, settings.index, settings.planning_thresholds());
    const Box2 box = settings.mechanism.reachable_box();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(box.lo.x(), box.hi.x()), uy(box.lo.y(), box.hi.y()), up(-0.5, 0.5);
    std::normal_distribution<double> g(0.0, spread);
    for (;;) {
        const Pose s{ux(rng), uy(rng), up(rng)};
        const ModeSet a = ev.valid_modes(s);
        if (a.empty()) continue;
        const Pose e{s.x + g(rng), s.y + g(rng), s.phi + g(rng) / settings.mechanism.characteristic_length()};
        const ModeSet b = ev.valid_modes(e);
        if (!b.empty() && (a & b).empty()) return {s, e};
    }
}

}  // namespace vam::test
