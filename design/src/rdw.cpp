// The RDW of one design on the batch evaluator. A design search evaluates thousands of
// these, so the work per node is cut where the result cannot change: a node leaves the
// batch as soon as one orientation fails it (the range's ends first, where the
// binding orientations usually are), and the exact sweep test (vam::sweep_reachable,
// scalar) runs only on the nodes that pass every sampled orientation.

#include "vam/design/rdw.hpp"

#include <algorithm>
#include <cmath>

#include "vam/validity/batch.hpp"
#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/base/parallel.hpp"

#include "grid_nodes.hpp"

namespace vam::design {
namespace {

PositionGrid grid_of(const Mechanism& mechanism, const std::vector<double>& phis, const RdwSettings& s) {
    Box2 box = mechanism.reachable_box(phis.front());
    for (double phi : phis) {
        const Box2 b = mechanism.reachable_box(phi);
        box.lo = box.lo.cwiseMin(b.lo);
        box.hi = box.hi.cwiseMax(b.hi);
    }
    int n = s.grid;
    if (s.step > 0.0) {
        const double nodes = detail::grid_nodes_per_axis(box, s.step);
        if (!(nodes <= PositionGrid::kMaxGridSize)) {
            throw_invalid("final_step", "a step of " + number_text(s.step) + " needs more than " +
                                            std::to_string(PositionGrid::kMaxGridSize) + " nodes per axis");
        }
        n = std::max(PositionGrid::kMinGridSize, static_cast<int>(nodes));
    }
    return PositionGrid::covering(box, n);
}

// The orientations in the order they are tried: both ends first.
std::vector<double> evaluation_order(std::vector<double> phis) {
    if (phis.size() > 2) std::rotate(phis.begin() + 1, phis.end() - 1, phis.end());
    return phis;
}

ModeSet holding(const BatchEvaluation& e, std::size_t i, Criterion c) {
    switch (c) {
        case Criterion::Both: return e.valid[i];
        case Criterion::Psi: return e.psi_holds[i];
        case Criterion::Kappa: return e.kappa_holds[i];
    }
    return ModeSet{};
}

}  // namespace

RdwResult regular_dextrous_workspace(const Mechanism& mechanism, const RdwSettings& s) {
    s.thresholds.validate();
    if (s.threads < 1 || s.threads > 256) throw_invalid("threads", "must lie in [1, 256]");
    if (!(s.step >= 0.0) || !std::isfinite(s.step)) throw_invalid("step", "must be a positive number (or 0)");
    const std::vector<double> phis = s.sweep.samples_rad();
    RdwResult r;
    r.grid = grid_of(mechanism, phis, s);
    const PositionGrid& g = r.grid;
    r.good.assign(g.size(), 0);
    if (s.per_mode) r.good_modes.assign(g.size(), ModeSet{});
    if (s.shades) r.sweepable.assign(g.size(), 0);
    const std::vector<double> order = evaluation_order(phis);
    const BatchEvaluator evaluator(mechanism, IndexOptions{}, s.thresholds);
    const unsigned wanted = s.criterion == Criterion::Both ? kBatchValid : kBatchCriteria;

    const auto row = [&](int iy, PoseBatch& batch, BatchEvaluation& out) {
        std::vector<int> alive(static_cast<std::size_t>(g.nx));
        for (int ix = 0; ix < g.nx; ++ix) alive[ix] = ix;
        std::vector<ModeSet> modes(alive.size(), ModeSet::all());
        std::vector<std::uint8_t> vam(alive.size(), 1);
        for (double phi : order) {
            batch.clear();
            for (int ix : alive) batch.push_back(Pose{g.node(ix, iy).x(), g.node(ix, iy).y(), phi});
            evaluator.evaluate(batch, out, wanted);
            std::size_t kept = 0;
            for (std::size_t n = 0; n < alive.size(); ++n) {
                const ModeSet holds = holding(out, n, s.criterion);
                const bool v = vam[n] && !holds.empty();
                const ModeSet m = s.per_mode ? (modes[n] & holds) : ModeSet{};
                if (!v && m.empty()) continue;
                alive[kept] = alive[n], vam[kept] = v, modes[kept] = m;
                ++kept;
            }
            alive.resize(kept), vam.resize(kept), modes.resize(kept);
            if (alive.empty()) break;
        }
        for (std::size_t n = 0; n < alive.size(); ++n) {
            const Vec2 p = g.node(alive[n], iy);
            if (!s.shades && !sweep_reachable(mechanism, p, phis.front(), phis.back())) continue;
            const std::size_t node = g.index(alive[n], iy);
            r.good[node] = vam[n];
            if (s.per_mode) r.good_modes[node] = modes[n];
        }
        if (s.shades) {
            for (int ix = 0; ix < g.nx; ++ix) {
                const std::size_t node = g.index(ix, iy);
                r.sweepable[node] = sweep_reachable(mechanism, g.node(ix, iy), phis.front(), phis.back());
                if (!r.sweepable[node]) {
                    r.good[node] = 0;
                    if (s.per_mode) r.good_modes[node] = ModeSet{};
                }
            }
        }
    };

    // Rows over the threads, each worker with its own batch; the first failure is rethrown.
    const int workers = std::min(s.threads, g.ny);
    std::vector<PoseBatch> batches(static_cast<std::size_t>(std::max(workers, 1)));
    std::vector<BatchEvaluation> outs(batches.size());
    parallel_for(static_cast<std::size_t>(g.ny), ParallelOptions{std::max(workers, 1), {}},
                 [&](std::size_t iy, int worker) { row(static_cast<int>(iy), batches[worker], outs[worker]); });

    r.vam = largest_inscribed_disc(g, r.good);
    if (s.per_mode) {
        std::vector<std::uint8_t> mask(g.size());
        for (int n = 1; n <= 8; ++n) {
            const ActuatingMode mode = ActuatingMode::from_number(n);
            for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = r.good_modes[i].contains(mode);
            r.modes[n - 1] = largest_inscribed_disc(g, mask);
        }
    }
    return r;
}

}  // namespace vam::design
