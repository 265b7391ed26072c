#include "vam/path/simplify.hpp"

#include <algorithm>
#include <random>

#include "vam/path/screened_motion.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/base/error.hpp"

namespace vam {
namespace {

/// Cuts that save less than this (path metric) are not tried: they only add waypoints.
constexpr double kMinCut = 1e-4;

class Simplifier {
public:
    Simplifier(const PlanningSettings& s)
        : ev_(s.planning_evaluator()), rho_(s.mechanism.characteristic_length()),
          step_(s.check_step), switch_cost_(s.switch_cost) {}

    double cost(const std::vector<Waypoint>& w, std::size_t from, std::size_t to) const {
        double c = 0.0;
        for (std::size_t i = from; i < to; ++i)
            c += w[i].mode == w[i + 1].mode ? pose_distance(w[i].pose, w[i + 1].pose, rho_) : switch_cost_;
        return c;
    }
    bool motion_ok(const Pose& a, const Pose& b, ActuatingMode m) const {
        ModeSet only;
        only.insert(m);
        return !motion::screened_motion_valid_modes(ev_, a, b, only, rho_, step_).empty();
    }
    bool valid(const Pose& p, ActuatingMode m) const { return ev_.is_valid(p, m); }

    // Zero-length motions and runs of switches at one pose (m1 -> m2 -> m3 is m1 -> m3).
    static void tidy(std::vector<Waypoint>& w) {
        std::vector<Waypoint> out;
        for (const Waypoint& p : w) {
            if (!out.empty() && motion::same_pose(out.back().pose, p.pose)) {
                if (out.back().mode == p.mode) continue;
                if (out.size() >= 2 && motion::same_pose(out[out.size() - 2].pose, p.pose) &&
                    out[out.size() - 2].mode != out.back().mode) {
                    out.pop_back();  // the middle of two switches at one pose
                    if (out.back().mode == p.mode) continue;
                }
            }
            out.push_back(p);
        }
        w.swap(out);
    }

    // Replaces w[i..j] by a motion in w[i]'s mode to w[j]'s pose, then a switch to w[j]'s
    // mode if needed; true when that is valid and cheaper.
    bool try_connect(std::vector<Waypoint>& w, std::size_t i, std::size_t j) const {
        const ActuatingMode m = w[i].mode;
        const bool needs_switch = w[j].mode != m;
        const double new_cost = pose_distance(w[i].pose, w[j].pose, rho_) + (needs_switch ? switch_cost_ : 0.0);
        if (!(new_cost < cost(w, i, j) - 1e-12)) return false;
        if (needs_switch && !valid(w[j].pose, m)) return false;
        if (!motion_ok(w[i].pose, w[j].pose, m)) return false;
        std::vector<Waypoint> mid;
        if (needs_switch) mid.push_back(Waypoint{w[j].pose, m});
        w.erase(w.begin() + static_cast<long>(i) + 1, w.begin() + static_cast<long>(j));
        w.insert(w.begin() + static_cast<long>(i) + 1, mid.begin(), mid.end());
        return true;
    }

    bool greedy_shortcuts(std::vector<Waypoint>& w) const {
        bool changed = false;
        for (std::size_t i = 0; i + 2 < w.size(); ++i)
            for (std::size_t j = w.size() - 1; j > i + 1; --j)
                if (try_connect(w, i, j)) {
                    changed = true;
                    break;
                }
        return changed;
    }

    // OMPL PathSimplifier::shortcutPath: join points inside two different motions.
    bool random_shortcuts(std::vector<Waypoint>& w, int attempts, std::mt19937& rng) const {
        bool changed = false;
        for (int n = 0; n < attempts; ++n) {
            std::vector<std::size_t> motions;  // index of each motion's first waypoint
            for (std::size_t i = 0; i + 1 < w.size(); ++i)
                if (w[i].mode == w[i + 1].mode) motions.push_back(i);
            if (motions.size() < 2) return changed;
            std::uniform_int_distribution<std::size_t> pick(0, motions.size() - 1);
            std::size_t a = motions[pick(rng)], b = motions[pick(rng)];
            if (a == b) continue;
            if (a > b) std::swap(a, b);
            std::uniform_real_distribution<double> u(0.0, 1.0);
            const Pose p = interpolate(w[a].pose, w[a + 1].pose, u(rng));
            const Pose q = interpolate(w[b].pose, w[b + 1].pose, u(rng));
            const ActuatingMode ma = w[a].mode, mb = w[b].mode;
            const bool sw = ma != mb;
            const double old_cost = pose_distance(p, w[a + 1].pose, rho_) + cost(w, a + 1, b) +
                                    pose_distance(w[b].pose, q, rho_);
            const double new_cost = pose_distance(p, q, rho_) + (sw ? switch_cost_ : 0.0);
            if (!(new_cost < old_cost - 1e-12)) continue;
            if (!motion_ok(w[a].pose, p, ma) || !motion_ok(p, q, ma) || (sw && !valid(q, mb)) ||
                !motion_ok(q, w[b + 1].pose, mb))
                continue;
            std::vector<Waypoint> mid{Waypoint{p, ma}, Waypoint{q, ma}};
            if (sw) mid.push_back(Waypoint{q, mb});
            w.erase(w.begin() + static_cast<long>(a) + 1, w.begin() + static_cast<long>(b) + 1);
            w.insert(w.begin() + static_cast<long>(a) + 1, mid.begin(), mid.end());
            changed = true;
        }
        return changed;
    }

    // A switch w[s] -> w[s+1] between motions P -> S (mode a) and S -> N (mode b): try
    // switch poses Q on P -> S and on S -> N; take the cheapest valid one.
    bool move_switches(std::vector<Waypoint>& w, int samples) const {
        bool changed = false;
        for (std::size_t s = 1; s + 2 < w.size(); ++s) {
            if (w[s].mode == w[s + 1].mode || w[s - 1].mode != w[s].mode || w[s + 1].mode != w[s + 2].mode) continue;
            const Pose P = w[s - 1].pose, S = w[s].pose, N = w[s + 2].pose;
            const ActuatingMode a = w[s].mode, b = w[s + 1].mode;
            const double base = pose_distance(P, S, rho_) + pose_distance(S, N, rho_);
            double best = base - 1e-12;
            Pose best_q = S;
            for (int side = 0; side < 2; ++side)
                for (int k = 1; k < samples; ++k) {
                    const double t = static_cast<double>(k) / samples;
                    const Pose q = side == 0 ? interpolate(P, S, t) : interpolate(S, N, t);
                    const double c = pose_distance(P, q, rho_) + pose_distance(q, N, rho_);
                    if (!(c < best)) continue;
                    if (!valid(q, a) || !valid(q, b) || !motion_ok(P, q, a) || !motion_ok(q, N, b)) continue;
                    best = c;
                    best_q = q;
                }
            if (best < base - 1e-12) {
                w[s].pose = best_q;
                w[s + 1].pose = best_q;
                changed = true;
            }
        }
        return changed;
    }

    // Corner cutting: the corner at a waypoint between two motions is replaced by a point
    // on each, a distance d from it, and one motion between them, the only motion it
    // checks: the rest of the two motions are parts of motions already checked (the
    // same straight line in the path metric, the same singularity signs). d is t times
    // the shorter of the two, the largest t of 1/2, 1/4, 1/8 whose cut is valid. Where a
    // switch sits at the corner (w[s] and w[s + 1] at one pose) the new motion is made
    // in the mode before it, the switch moving to its end, or in the mode after it, the
    // switch moving to its start. One pass over the path; returns the cost it saved.
    double cut_corners(std::vector<Waypoint>& w) const {
        double saved = 0.0;
        for (std::size_t i = 1; i + 1 < w.size(); ++i) {
            const bool at_switch = i + 2 < w.size() && w[i].mode != w[i + 1].mode &&
                                   motion::same_pose(w[i].pose, w[i + 1].pose) && w[i - 1].mode == w[i].mode &&
                                   w[i + 2].mode == w[i + 1].mode;
            const std::size_t next = at_switch ? i + 2 : i + 1;
            if (!at_switch && (w[i - 1].mode != w[i].mode || w[i + 1].mode != w[i].mode)) continue;
            const Pose a = w[i - 1].pose, c = w[i].pose, b = w[next].pose;
            const double la = pose_distance(a, c, rho_), lb = pose_distance(c, b, rho_);
            const double shorter = std::min(la, lb);
            if (!(shorter > kMinCut)) continue;
            for (double t = 0.5; t >= 0.125; t *= 0.5) {
                const Pose p = interpolate(c, a, t * shorter / la), q = interpolate(c, b, t * shorter / lb);
                const double gain = 2.0 * t * shorter - pose_distance(p, q, rho_);
                if (!(gain > kMinCut)) break;
                if (!at_switch) {
                    if (!motion_ok(p, q, w[i].mode)) continue;
                    const ActuatingMode m = w[i].mode;
                    w[i] = Waypoint{p, m};
                    w.insert(w.begin() + static_cast<long>(i) + 1, Waypoint{q, m});
                    ++i;  // on to the next corner of the input
                } else {
                    const ActuatingMode ma = w[i].mode, mb = w[i + 1].mode;
                    // p (a) -> q (a) | q (b), or p (a) | p (b) -> q (b).
                    const bool in_a = valid(q, mb) && motion_ok(p, q, ma);
                    if (!in_a && !(valid(p, ma) && motion_ok(p, q, mb))) continue;
                    w[i] = Waypoint{p, ma};
                    w[i + 1] = in_a ? Waypoint{q, ma} : Waypoint{p, mb};
                    w.insert(w.begin() + static_cast<long>(i) + 2, Waypoint{q, mb});
                    i += 2;
                }
                saved += gain;
                break;
            }
        }
        return saved;
    }

    // A motion shorter than min_length is a stop in a timed trajectory for no gain: fold
    // it into a neighbour. Each way out keeps the endpoints and never lengthens the path
    // (triangle inequality): merge it with the motion before or after it in its mode, or
    // move the switch at its far end to its near end (or the other way round). Returns
    // true when one was folded; a motion none of those can fold stays.
    bool fold_short_motion(std::vector<Waypoint>& w, double min_length) const {
        const std::size_t n = w.size();
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const ActuatingMode m = w[i].mode;
            if (w[i + 1].mode != m || !(pose_distance(w[i].pose, w[i + 1].pose, rho_) < min_length)) continue;
            const bool motion_before = i >= 1 && w[i - 1].mode == m;
            const bool motion_after = i + 2 < n && w[i + 2].mode == m;
            const bool switch_before = i >= 2 && w[i - 1].mode != m && w[i - 2].mode == w[i - 1].mode;
            const bool switch_after = i + 3 < n && w[i + 2].mode != m && w[i + 3].mode == w[i + 2].mode;
            if (motion_before && motion_ok(w[i - 1].pose, w[i + 1].pose, m)) {
                w.erase(w.begin() + static_cast<long>(i));
                return true;
            }
            if (motion_after && motion_ok(w[i].pose, w[i + 2].pose, m)) {
                w.erase(w.begin() + static_cast<long>(i) + 1);
                return true;
            }
            // X (a) -> P (a) | P (m) -> Q (m) ...  becomes  X (a) -> Q (a) | Q (m) ...
            if (switch_before) {
                const ActuatingMode a = w[i - 1].mode;
                if (valid(w[i + 1].pose, a) && motion_ok(w[i - 2].pose, w[i + 1].pose, a)) {
                    w[i - 1].pose = w[i + 1].pose;
                    w.erase(w.begin() + static_cast<long>(i));  // Q (m) follows Q (a) directly
                    return true;
                }
            }
            // ... P (m) -> Q (m) | Q (b) -> Y (b)  becomes  ... P (m) | P (b) -> Y (b)
            if (switch_after) {
                const ActuatingMode b = w[i + 2].mode;
                if (valid(w[i].pose, b) && motion_ok(w[i].pose, w[i + 3].pose, b)) {
                    w[i + 2].pose = w[i].pose;
                    w.erase(w.begin() + static_cast<long>(i) + 1);
                    return true;
                }
            }
        }
        return false;
    }

private:
    ModeEvaluator ev_;
    double rho_, step_, switch_cost_;
};

}  // namespace

void SimplifyOptions::validate() const {
    if (random_shortcuts < 0) throw_invalid("simplify.random_shortcuts", "must not be negative");
    if (switch_samples < 2) throw_invalid("simplify.switch_samples", "must be at least 2");
    if (rounds < 0) throw_invalid("simplify.rounds", "must not be negative");
    if (corner_passes < 0) throw_invalid("simplify.corner_passes", "must not be negative");
    require_finite("simplify.min_motion_length", min_motion_length);
    if (min_motion_length < 0.0) throw_invalid("simplify.min_motion_length", "must not be negative");
}

ModePath simplify_path(const PlanningSettings& settings, const ModePath& path, const SimplifyOptions& options) {
    settings.validate();
    options.validate();
    path.require_finite_waypoints();
    const Simplifier simplifier(settings);
    std::vector<Waypoint> w = path.waypoints;
    Simplifier::tidy(w);
    std::mt19937 rng(options.seed);
    for (int r = 0; r < options.rounds; ++r) {
        bool changed = simplifier.greedy_shortcuts(w);
        for (int k = 0; k < options.corner_passes; ++k) {
            const double saved = simplifier.cut_corners(w);
            changed |= saved > 0.0;
            if (!(saved > kMinCut)) break;
        }
        changed |= simplifier.random_shortcuts(w, options.random_shortcuts, rng);
        changed |= simplifier.move_switches(w, options.switch_samples);
        Simplifier::tidy(w);
        if (!changed) break;
    }
    // Each fold removes a waypoint, so this ends.
    if (options.min_motion_length > 0.0) {
        while (simplifier.fold_short_motion(w, options.min_motion_length)) Simplifier::tidy(w);
    }
    const double rho = settings.mechanism.characteristic_length();
    ModePath out{w};
    if (!(out.cost(rho, settings.switch_cost) <= path.cost(rho, settings.switch_cost))) return path;
    return out;
}

}  // namespace vam
