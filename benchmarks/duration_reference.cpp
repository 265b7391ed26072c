// The duration objective's time-optimal reference over lattice paths (duration_reference.hpp).

#include "duration_reference.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/kinematics/inverse_kinematics.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/path/verify.hpp"

namespace vam::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The shortest rest-to-rest time over `d` (>= 0) at speed limit v and acceleration limit a.
double reference_rest_to_rest(double d, double v, double a) {
    if (!(d > 0.0)) return 0.0;
    return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

struct Node {
    Pose pose;
    ModeSet modes;
    std::array<std::array<double, 3>, 8> q{};  ///< actuated joints per mode (index number - 1)
};

/// One node sequence's best schedule: modes per motion and its duration (runs + holds).
struct Schedule {
    double duration = kInf;
    std::vector<std::pair<int, int>> runs;  ///< (first node index in the sequence, mode number), in order
};

class Search {
public:
    Search(const PlanningSettings& s, const TrajectoryOptions& t, std::vector<Node> nodes)
        : settings_(s), timing_(t), nodes_(std::move(nodes)), ev_(s.planning_evaluator()),
          rho_(s.mechanism.characteristic_length()) {
        v_ = deg_to_rad(t.max_velocity_deg_s);
        a_ = deg_to_rad(t.max_acceleration_deg_s2);
    }

    /// The modes in which the straight motion between nodes u and v is valid.
    ModeSet edge(int u, int v) {
        const auto k = std::make_pair(u, v);
        if (const auto it = edges_.find(k); it != edges_.end()) return it->second;
        const ModeSet both = nodes_[u].modes & nodes_[v].modes;
        const ModeSet m = both.empty() ? both
                                       : motion::motion_valid_modes(ev_, nodes_[u].pose, nodes_[v].pose, both, rho_,
                                                                    settings_.check_step);
        return edges_[k] = m;
    }

    /// Lower bound of the run seq[j..i] in `mode` (index number - 1): each joint's net
    /// change (its sum of wrapped steps, wrapped: never more than the true travel) rest to rest.
    double run_bound(const std::vector<int>& seq, std::size_t j, std::size_t i, int mode) const {
        double t = 0.0;
        for (int k = 0; k < 3; ++k) {
            double net = 0.0;
            for (std::size_t p = j; p < i; ++p)
                net += std::remainder(nodes_[seq[p + 1]].q[mode][k] - nodes_[seq[p]].q[mode][k], 2.0 * M_PI);
            t = std::max(t, reference_rest_to_rest(std::abs(std::remainder(net, 2.0 * M_PI)), v_, a_));
        }
        return t;
    }

    /// The exact duration of the run seq[j..i] in `mode`, memoised; inf if it cannot be timed.
    double run_time(const std::vector<int>& seq, std::size_t j, std::size_t i, int mode) {
        std::vector<int> key(seq.begin() + static_cast<long>(j), seq.begin() + static_cast<long>(i) + 1);
        key.push_back(mode);
        if (const auto it = runs_.find(key); it != runs_.end()) return it->second;
        ModePath run;
        for (std::size_t p = j; p <= i; ++p)
            run.waypoints.push_back(Waypoint{nodes_[seq[p]].pose, ActuatingMode::from_number(mode + 1)});
        double d = kInf;
        try {
            d = time_parameterize(settings_, run, timing_).duration;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
        }
        return runs_[key] = d;
    }
    std::size_t runs_timed() const { return runs_.size(); }

    /// Dynamic programming over (node of the sequence, mode) of contiguous single-mode
    /// runs with a hold between them. `valid(p, m)`: motion p valid in mode m. With
    /// `exact`, runs are timed (only those that can still beat `cutoff`); otherwise bounded.
    template <class Valid>
    Schedule schedule(const std::vector<int>& seq, const Valid& valid, bool exact, double cutoff) {
        const std::size_t n = seq.size();
        std::vector<std::array<double, 8>> best(n);
        std::vector<std::array<std::pair<int, int>, 8>> from(n);
        for (auto& b : best) b.fill(kInf);
        for (std::size_t i = 1; i < n; ++i) {
            for (int m = 0; m < 8; ++m) {
                for (std::size_t j = i; j-- > 0;) {
                    if (!valid(j, m)) break;
                    double start = kInf;
                    int prev = -1;
                    if (j == 0) start = 0.0;
                    else
                        for (int p = 0; p < 8; ++p)
                            if (p != m && best[j][p] + timing_.switch_duration_s < start)
                                start = best[j][p] + timing_.switch_duration_s, prev = p;
                    if (!(start < kInf)) continue;
                    const double lb = start + run_bound(seq, j, i, m);
                    if (!(lb < cutoff) || !(lb < best[i][m])) continue;
                    const double total = exact ? start + run_time(seq, j, i, m) : lb;
                    if (total < best[i][m]) best[i][m] = total, from[i][m] = {static_cast<int>(j), prev};
                }
            }
        }
        Schedule out;
        int last = -1;
        for (int m = 0; m < 8; ++m)
            if (best[n - 1][m] < out.duration) out.duration = best[n - 1][m], last = m;
        for (std::size_t i = n - 1; last >= 0;) {
            const auto [j, prev] = from[i][last];
            out.runs.emplace_back(j, last + 1);
            last = prev;
            i = static_cast<std::size_t>(j);
            if (i == 0) break;
        }
        std::reverse(out.runs.begin(), out.runs.end());
        return out;
    }

    ModePath path(const std::vector<int>& seq, const Schedule& s) const {
        ModePath p;
        for (std::size_t r = 0; r < s.runs.size(); ++r) {
            const std::size_t j = static_cast<std::size_t>(s.runs[r].first);
            const std::size_t i = r + 1 < s.runs.size() ? static_cast<std::size_t>(s.runs[r + 1].first) : seq.size() - 1;
            for (std::size_t k = j; k <= i; ++k)
                p.waypoints.push_back(Waypoint{nodes_[seq[k]].pose, ActuatingMode::from_number(s.runs[r].second)});
        }
        return p;
    }

    const std::vector<Node>& nodes() const { return nodes_; }

private:
    const PlanningSettings& settings_;
    const TrajectoryOptions& timing_;
    std::vector<Node> nodes_;
    ModeEvaluator ev_;
    double rho_, v_ = 0.0, a_ = 0.0;
    std::map<std::pair<int, int>, ModeSet> edges_;
    std::map<std::vector<int>, double> runs_;
};

std::optional<Node> make_node(const Mechanism& m, const ModeEvaluator& ev, const Pose& pose) {
    Node n;
    n.pose = pose;
    n.modes = ev.valid_modes(pose);
    if (n.modes.empty()) return std::nullopt;
    Posture posture;
    if (!inverse_kinematics(m, pose, posture)) return std::nullopt;
    for (const ActuatingMode& mode : all_actuating_modes())
        n.q[static_cast<std::size_t>(mode.number() - 1)] = actuated_joints(m, posture, mode);
    return n;
}

}  // namespace

DurationReference duration_reference(const PlanningSettings& settings, const Pose& start, const Pose& goal,
                                     const TrajectoryOptions& timing, const DurationReferenceOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    DurationReference out;
    const Mechanism& mech = settings.mechanism;
    const ModeEvaluator ev = settings.planning_evaluator();
    std::vector<Node> nodes;
    const auto s = make_node(mech, ev, start), g = make_node(mech, ev, goal);
    if (!s || !g) throw Error(Error::Kind::InvalidInput, "query", "the start or goal is valid in no mode");
    nodes.push_back(*s);
    nodes.push_back(*g);
    const int nphi = std::max(1, options.grid_phi), nxy = std::max(2, options.grid_xy);
    for (int f = 0; f < nphi; ++f) {
        const double phi = nphi == 1 ? 0.5 * (start.phi + goal.phi)
                                     : start.phi + std::remainder(goal.phi - start.phi, 2.0 * M_PI) * f / (nphi - 1);
        const Box2 box = mech.reachable_box(phi);
        for (int ix = 0; ix < nxy; ++ix)
            for (int iy = 0; iy < nxy; ++iy) {
                // Cell centres: the box's edges are rarely reachable.
                const Pose p{box.lo.x() + (box.hi.x() - box.lo.x()) * (ix + 0.5) / nxy,
                             box.lo.y() + (box.hi.y() - box.lo.y()) * (iy + 0.5) / nxy, phi};
                if (auto n = make_node(mech, ev, p)) nodes.push_back(*n);
            }
    }
    out.nodes = nodes.size();
    Search search(settings, timing, std::move(nodes));
    const int count = static_cast<int>(search.nodes().size());

    // Every sequence start, via..., goal with distinct via nodes, by number of vias.
    std::vector<std::vector<int>> sequences{{0, 1}};
    for (int k = 1; k <= options.max_via; ++k) {
        std::vector<int> via(static_cast<std::size_t>(k), 2);
        while (true) {
            bool distinct = true;
            for (int a = 0; a + 1 < k; ++a)
                if (via[static_cast<std::size_t>(a)] == via[static_cast<std::size_t>(a) + 1]) distinct = false;
            if (distinct) {
                std::vector<int> seq{0};
                seq.insert(seq.end(), via.begin(), via.end());
                seq.push_back(1);
                sequences.push_back(seq);
            }
            int a = k - 1;
            while (a >= 0 && ++via[static_cast<std::size_t>(a)] == count) via[static_cast<std::size_t>(a--)] = 2;
            if (a < 0) break;
        }
    }
    // By number of vias (a complete search of the shorter sequences first gives the
    // longer ones a good duration to beat), and within that most promising first, by the
    // bound over the node modes alone, so that the best so far prunes early.
    std::vector<std::tuple<std::size_t, double, std::size_t>> order;
    for (std::size_t k = 0; k < sequences.size(); ++k) {
        const std::vector<int>& seq = sequences[k];
        const auto node_valid = [&](std::size_t p, int m) {
            const ActuatingMode mode = ActuatingMode::from_number(m + 1);
            return search.nodes()[seq[p]].modes.contains(mode) && search.nodes()[seq[p + 1]].modes.contains(mode);
        };
        const double lb = search.schedule(seq, node_valid, false, kInf).duration;
        if (lb < kInf) order.emplace_back(seq.size(), lb, k);
    }
    std::sort(order.begin(), order.end());
    out.sequences = sequences.size();
    out.pruned = sequences.size() - order.size();
    const ModeEvaluator exact = settings.exact_evaluator();
    for (std::size_t o = 0; o < order.size(); ++o) {
        const auto [size, lb, k] = order[o];
        if (!(lb < out.duration)) {  // sorted within a size: the rest of it is bounded no better
            std::size_t e = o;
            while (e < order.size() && std::get<0>(order[e]) == size) ++e;
            out.pruned += e - o;
            o = e - 1;
            continue;
        }
        if (elapsed() > options.time_limit_s) {
            out.complete = false;
            break;
        }
        const std::vector<int>& seq = sequences[k];
        std::vector<ModeSet> along(seq.size() - 1);
        bool any = true;
        for (std::size_t p = 0; p + 1 < seq.size() && any; ++p) {
            along[p] = search.edge(seq[p], seq[p + 1]);
            any = !along[p].empty();
        }
        if (!any) continue;
        const auto edge_valid = [&](std::size_t p, int m) { return along[p].contains(ActuatingMode::from_number(m + 1)); };
        const Schedule sch = search.schedule(seq, edge_valid, true, out.duration);
        if (!(sch.duration < out.duration)) continue;
        const ModePath path = search.path(seq, sch);
        const PathCheck check = verify_path(exact, path, 0.0, start, goal);
        if (!check.ok) continue;
        double whole = kInf;
        try {
            whole = time_parameterize(settings, path, timing).duration;
        } catch (const Error& e) {
            if (e.kind() != Error::Kind::InvalidInput) throw;
            continue;
        }
        if (whole < out.duration) {
            out.duration = whole;
            out.path = path;
        }
    }
    out.runs_timed = search.runs_timed();
    out.seconds = elapsed();
    return out;
}

}  // namespace vam::bench
