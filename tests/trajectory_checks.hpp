#pragma once
// Checks of a timed trajectory from its output samples alone (docs/conventions.md section 8): limits by
// divided differences, validity under the exact thresholds, rest at the rest instants and
// nowhere else.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "vam/validity/mode_evaluator.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::test {

/// Largest |k-th divided difference| x k! of the actuated joints over windows of k + 1
/// samples in one mode, spaced at least `min_gap` apart: by the mean-value theorem for
/// divided differences it never exceeds the largest |d^k q / dt^k| (for q in C^(k-1) with
/// a bounded k-th derivative it is a weighted average of it).
inline double peak_divided_difference(const vam::Trajectory& tr, int k, double min_gap) {
    double peak = 0.0;
    const auto& s = tr.samples;
    for (std::size_t j = static_cast<std::size_t>(k); j < s.size(); ++j) {
        bool ok = true;
        for (int i = 1; i <= k && ok; ++i) {
            ok = s[j - i].mode == s[j].mode && s[j - i + 1].t - s[j - i].t >= min_gap;
        }
        if (!ok) continue;
        for (int leg = 0; leg < 3; ++leg) {
            std::vector<double> d(static_cast<std::size_t>(k + 1));
            for (int i = 0; i <= k; ++i) d[static_cast<std::size_t>(i)] = s[j - static_cast<std::size_t>(k - i)].q[leg];
            for (int order = 1; order <= k; ++order)
                for (int i = k; i >= order; --i)
                    d[static_cast<std::size_t>(i)] = (d[static_cast<std::size_t>(i)] - d[static_cast<std::size_t>(i - 1)]) /
                                                     (s[j - static_cast<std::size_t>(k - i)].t -
                                                      s[j - static_cast<std::size_t>(k - i + order)].t);
            double factorial = 1.0;
            for (int i = 2; i <= k; ++i) factorial *= i;
            peak = std::max(peak, std::abs(d[static_cast<std::size_t>(k)]) * factorial);
        }
    }
    return peak;
}

/// Every sample valid in its mode under the exact thresholds.
inline void check_samples_valid(const vam::Trajectory& tr, const ModeEvaluator& exact) {
    int invalid = 0;
    for (const auto& s : tr.samples)
        if (!exact.is_valid(s.pose, s.mode)) ++invalid;
    CHECK(invalid == 0);
}

/// The instants at which the trajectory must be at rest: start, end, each switch hold's
/// start and end, each reported stop.
inline std::vector<double> rest_instants(const vam::Trajectory& tr) {
    std::vector<double> r{0.0, tr.duration};
    for (const auto& e : tr.switches) {
        r.push_back(e.t_start);
        r.push_back(e.t_end);
    }
    for (const auto& s : tr.stops) r.push_back(s.t);
    return r;
}

/// At rest at every rest instant: a joint moves at most amax h^2 / 2 within h of it. And
/// (when `no_other_stops`) nowhere else: an interval of samples that contains a stop has
/// every joint move by at most amax h^2 / 2, so every interval that touches no rest
/// instant, nor is next to one, must move some joint by more.
inline void check_rest(const vam::Trajectory& tr, double amax, bool no_other_stops) {
    const std::vector<double> rests = rest_instants(tr);
    auto is_rest = [&](double t) {
        return std::any_of(rests.begin(), rests.end(), [&](double r) { return std::abs(r - t) < 1e-9; });
    };
    // The interval next to one that ends at a rest instant moves by little more than
    // amax h^2 / 2 as well (decelerating at the limit): such neighbours are not judged.
    auto near_rest = [&](double a, double b) {
        return std::any_of(rests.begin(), rests.end(), [&](double r) { return r >= a - 1e-9 && r <= b + 1e-9; });
    };
    auto in_hold = [&](double a, double b) {
        return std::any_of(tr.switches.begin(), tr.switches.end(),
                           [&](const vam::SwitchEvent& e) { return a >= e.t_start - 1e-9 && b <= e.t_end + 1e-9; });
    };
    int moving_at_rest = 0, stopped_elsewhere = 0;
    std::ostringstream where;
    for (std::size_t j = 1; j < tr.samples.size(); ++j) {
        const auto& p = tr.samples[j - 1];
        const auto& s = tr.samples[j];
        if (p.mode != s.mode) continue;
        const double h = s.t - p.t;
        double moved = 0.0;
        for (int i = 0; i < 3; ++i) moved = std::max(moved, std::abs(s.q[i] - p.q[i]));
        const double bound = 0.5 * amax * h * h;
        if (is_rest(p.t) || is_rest(s.t)) {
            if (moved > bound * 1.05 + 1e-12) ++moving_at_rest;
        } else if (no_other_stops && !in_hold(p.t, s.t) && !near_rest(p.t - h, s.t + h) && !(moved > bound)) {
            if (++stopped_elsewhere <= 3) where << std::setprecision(10) << " t = " << p.t << " to " << s.t << " (moved " << moved << ", bound " << bound << ");";
        }
    }
    CHECK(moving_at_rest == 0);
    INFO("nearly still:" << where.str());
    CHECK(stopped_elsewhere == 0);
}

}  // namespace vam::test
