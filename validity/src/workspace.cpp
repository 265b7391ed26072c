// Workspace analysis (paper section 3, Tables 2 and 3, Figures 3 and 4).

#include "vam/validity/workspace.hpp"

#include <algorithm>
#include <cmath>

#include "vam/validity/batch.hpp"
#include "vam/base/error.hpp"
#include "vam/base/parallel.hpp"

namespace vam {

std::string to_string(WorkspaceCriterion criterion) {
    switch (criterion) {
        case WorkspaceCriterion::Psi: return "psi";
        case WorkspaceCriterion::KappaJ: return "kappa_J";
        case WorkspaceCriterion::KappaA: return "kappa_A";
    }
    return "?";
}

std::string ModeChoice::label() const { return vam_ ? "VAM" : std::to_string(mode_.number()); }

PositionGrid PositionGrid::covering(const Box2& box, int n) {
    if (n < kMinGridSize || n > kMaxGridSize) {
        throw_invalid("grid", "must lie in [" + std::to_string(kMinGridSize) + ", " + std::to_string(kMaxGridSize) +
                                  "] positions per axis, got " + std::to_string(n));
    }
    const Vec2 extent = box.hi - box.lo;
    if (!(extent.x() > 0.0) || !(extent.y() > 0.0) || !extent.allFinite()) {
        throw_invalid("grid", "the box to cover is empty: no position is reachable");
    }
    PositionGrid g;
    g.step = extent.maxCoeff() / (n - 1);
    const auto count = [&](double length) { return std::max(2, 1 + static_cast<int>(std::ceil(length / g.step - 1e-9))); };
    g.nx = count(extent.x());
    g.ny = count(extent.y());
    const Vec2 span = g.step * Vec2(g.nx - 1, g.ny - 1);
    g.origin = 0.5 * (box.lo + box.hi) - 0.5 * span;
    return g;
}

Box2 PositionGrid::bounds() const {
    const Vec2 half(0.5 * step, 0.5 * step);
    return Box2{origin - half, node(nx - 1, ny - 1) + half};
}

void WorkspaceOptions::validate() const {
    thresholds.validate();
    for (double length : {kappa_j_length, kappa_a_length}) {
        require_finite("normalizing length", length);
        if (length < 0.0) throw_invalid("normalizing length", "must be positive (or 0 for the default)");
    }
    if (grid < PositionGrid::kMinGridSize || grid > PositionGrid::kMaxGridSize) {
        throw_invalid("grid", "must lie in [" + std::to_string(PositionGrid::kMinGridSize) + ", " +
                                  std::to_string(PositionGrid::kMaxGridSize) + "], got " + std::to_string(grid));
    }
    if (threads < 1 || threads > 256) throw_invalid("threads", "must lie in [1, 256], got " + std::to_string(threads));
}

IndexOptions WorkspaceOptions::index_options(WorkspaceCriterion criterion) const {
    IndexOptions o;
    o.index = criterion == WorkspaceCriterion::KappaA ? ConditionIndex::A : ConditionIndex::J;
    o.normalizing_length = criterion == WorkspaceCriterion::KappaA ? kappa_a_length : kappa_j_length;
    return o;
}

CriteriaEvaluator::CriteriaEvaluator(const Mechanism& mechanism, const WorkspaceOptions& options)
    : j_(mechanism, options.index_options(WorkspaceCriterion::KappaJ), options.thresholds),
      a_(mechanism, options.index_options(WorkspaceCriterion::KappaA), options.thresholds),
      min_inv_kappa_(options.thresholds.min_inv_kappa),
      // The same bound as ModeEvaluator: psi < max_psi <=> cos psi > cos max_psi.
      min_cos_psi_(options.thresholds.max_psi_deg >= 90.0 ? 0.0 : std::cos(deg_to_rad(options.thresholds.max_psi_deg))) {}

CriterionModes CriteriaEvaluator::evaluate(const Pose& pose, unsigned wanted) const {
    CriterionModes out{};
    const auto collect = [](const PoseEvaluation& e, auto&& holds) {
        std::uint8_t bits = 0;
        if (e.reachable && e.within_limits) {  // outside a joint limit: no mode (docs/conventions.md section 7)
            for (int n = 0; n < 8; ++n) {
                if (holds(e.modes[n])) bits |= static_cast<std::uint8_t>(1u << n);
            }
        }
        return ModeSet(bits);
    };
    PoseEvaluation e;
    if (wanted & 0x3u) {
        // psi does not depend on the index: one J evaluation serves psi and kappa_J.
        j_.evaluate(pose, e);
        out[0] = collect(e, [&](const ModeIndices& m) { return m.cos_psi > min_cos_psi_; });
        out[1] = collect(e, [&](const ModeIndices& m) { return m.inv_kappa > min_inv_kappa_; });
    }
    if (wanted & 0x4u) {
        a_.evaluate(pose, e);
        out[2] = collect(e, [&](const ModeIndices& m) { return m.inv_kappa > min_inv_kappa_; });
    }
    return out;
}

namespace {

// Runs row(iy) for every iy in [0, rows) on `threads` threads, progress reported by
// the caller's thread.
template <class RowFn>
void for_each_row(int rows, int threads, const std::function<void(double)>& progress, RowFn&& row) {
    parallel_for(static_cast<std::size_t>(rows), ParallelOptions{threads, progress},
                 [&](std::size_t iy, int) { row(static_cast<int>(iy)); });
}

// Poses of one grid row (each tagged with its caller's index) and the criteria there.
class RowBatch {
public:
    void clear() {
        poses_.clear();
        tags_.clear();
    }
    void add(const Vec2& p, double phi, std::size_t tag = 0) {
        poses_.push_back(Pose{p.x(), p.y(), phi});
        tags_.push_back(tag);
    }
    std::size_t size() const noexcept { return tags_.size(); }
    std::size_t tag(std::size_t i) const noexcept { return tags_[i]; }
    CriterionModes holds(std::size_t i) const {
        return {scratch_.psi_holds[i], scratch_.kappa_holds[i], scratch_.second_kappa_holds[i]};
    }

private:
    friend class BatchCriteria;
    PoseBatch poses_;
    std::vector<std::size_t> tags_;
    BatchEvaluation scratch_;
};

// CriteriaEvaluator over a batch, in one pass: the J index gives psi and kappa_J (psi
// does not depend on the index), the A index, second, kappa_A; the same decisions,
// bit for bit.
class BatchCriteria {
public:
    BatchCriteria(const Mechanism& mechanism, const WorkspaceOptions& options)
        : evaluator_(mechanism, options.index_options(WorkspaceCriterion::KappaJ), options.thresholds,
                     options.index_options(WorkspaceCriterion::KappaA)) {}

    void evaluate(RowBatch& row) const {
        evaluator_.evaluate(row.poses_, row.scratch_, kBatchCriteria | kBatchSecondKappa);
    }

private:
    BatchEvaluator evaluator_;
};

}  // namespace

double WorkspaceSlice::area(WorkspaceCriterion criterion, ModeSet modes) const {
    std::size_t count = 0;
    for (const auto& h : holds) count += (h[static_cast<int>(criterion)] & modes).empty() ? 0 : 1;
    return static_cast<double>(count) * grid.cell_area();
}

std::array<double, 8> WorkspaceSlice::area_ratio_percent(WorkspaceCriterion criterion) const {
    // Table 2: area in one AM over area in at least one AM; both are node counts times
    // the same cell area.
    std::array<std::size_t, 8> in_mode{};
    std::size_t in_any = 0;
    for (const auto& h : holds) {
        const std::uint8_t bits = h[static_cast<int>(criterion)].bits();
        if (bits) ++in_any;
        for (int n = 0; n < 8; ++n) in_mode[n] += (bits >> n) & 1u;
    }
    std::array<double, 8> percent{};
    for (int n = 0; n < 8; ++n) {
        percent[n] = in_any ? 100.0 * static_cast<double>(in_mode[n]) / static_cast<double>(in_any) : 0.0;
    }
    return percent;
}

WorkspaceSlice compute_workspace_slice(const Mechanism& mechanism, double phi, const WorkspaceOptions& options) {
    options.validate();
    require_finite("phi", phi);
    WorkspaceSlice s;
    s.phi = phi;
    s.grid = PositionGrid::covering(mechanism.reachable_box(phi), options.grid);
    s.holds.assign(s.grid.size(), CriterionModes{});
    const BatchCriteria evaluator(mechanism, options);
    for_each_row(s.grid.ny, options.threads, options.progress, [&](int iy) {
        RowBatch row;
        for (int ix = 0; ix < s.grid.nx; ++ix) row.add(s.grid.node(ix, iy), phi);
        evaluator.evaluate(row);
        for (int ix = 0; ix < s.grid.nx; ++ix) s.holds[s.grid.index(ix, iy)] = row.holds(ix);
    });
    return s;
}

void OrientationSweep::validate() const {
    require_finite("phi range start", lo_deg);
    require_finite("phi range end", hi_deg);
    require_finite("phi step", step_deg);
    if (lo_deg > hi_deg) throw_invalid("phi range", "start must not exceed its end");
    if (!(step_deg > 0.0)) throw_invalid("phi step", "must be positive");
    if ((hi_deg - lo_deg) / step_deg > 10000.0) throw_invalid("phi step", "gives more than 10000 orientations");
}

std::vector<double> OrientationSweep::samples_rad() const {
    validate();
    std::vector<double> out;
    // Endpoints included; a last step shorter than step_deg lands exactly on hi_deg.
    const int steps = static_cast<int>(std::ceil((hi_deg - lo_deg) / step_deg - 1e-9));
    for (int k = 0; k < steps; ++k) out.push_back(deg_to_rad(lo_deg + k * step_deg));
    out.push_back(deg_to_rad(hi_deg));
    return out;
}

bool sweep_reachable(const Mechanism& mechanism, const Vec2& p, double phi_lo, double phi_hi) {
    // |C_i - A_i|^2 = |c_i|^2 + |u|^2 - 2 |u||c_i| cos(phi + arg c_i - arg u), u = A_i - P:
    // its extremes over the range are at the ends or where the cosine is +-1.
    const auto contains = [](double t0, double t1, double t) {  // t + 2 pi k in [t0, t1]?
        const double k = std::ceil((t0 - t) / (2.0 * kPi));
        return t + 2.0 * kPi * k <= t1;
    };
    for (int i = 0; i < 3; ++i) {
        const Vec2 u = mechanism.geometry().base_points[i] - p;
        const Vec2& c = mechanism.geometry().platform_points[i];
        const double shift = std::atan2(c.y(), c.x()) - std::atan2(u.y(), u.x());
        const double t0 = phi_lo + shift, t1 = phi_hi + shift;
        const double cos_min = contains(t0, t1, kPi) ? -1.0 : std::min(std::cos(t0), std::cos(t1));
        const double cos_max = contains(t0, t1, 0.0) ? 1.0 : std::max(std::cos(t0), std::cos(t1));
        const double base = c.squaredNorm() + u.squaredNorm(), amplitude = 2.0 * u.norm() * c.norm();
        const double far_sq = base - amplitude * cos_min, near_sq = base - amplitude * cos_max;
        const double lo = mechanism.min_reach(i), hi = mechanism.max_reach(i);
        if (!(far_sq <= hi * hi) || !(near_sq > lo * lo) || !(near_sq > 0.0)) return false;
    }
    return true;
}

DextrousMap::Shade DextrousMap::shade(std::size_t node, WorkspaceCriterion criterion, ModeChoice choice) const {
    if (!sweepable[node]) return Shade::CannotSweep;
    const int c = static_cast<int>(criterion);
    const bool good = choice.is_vam() ? ((good_vam[node] >> c) & 1u) != 0 : good_modes[node][c].contains(choice.mode());
    return good ? Shade::Good : Shade::FailsSomewhere;
}

std::vector<std::uint8_t> DextrousMap::good_mask(WorkspaceCriterion criterion, ModeChoice choice) const {
    std::vector<std::uint8_t> mask(grid.size());
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = shade(i, criterion, choice) == Shade::Good;
    return mask;
}

DextrousMap compute_dextrous_map(const Mechanism& mechanism, const OrientationSweep& sweep,
                                 const WorkspaceOptions& options) {
    options.validate();
    const std::vector<double> phis = sweep.samples_rad();
    Box2 box = mechanism.reachable_box(phis.front());
    for (double phi : phis) {
        const Box2 b = mechanism.reachable_box(phi);
        box.lo = box.lo.cwiseMin(b.lo);
        box.hi = box.hi.cwiseMax(b.hi);
    }
    DextrousMap map;
    map.sweep = sweep;
    map.grid = PositionGrid::covering(box, options.grid);
    map.sweepable.assign(map.grid.size(), 0);
    map.good_modes.assign(map.grid.size(), CriterionModes{});
    map.good_vam.assign(map.grid.size(), 0);
    const BatchCriteria evaluator(mechanism, options);
    for_each_row(map.grid.ny, options.threads, options.progress, [&](int iy) {
        std::vector<int> alive;  // the row's nodes where something can still hold
        std::vector<CriterionModes> good;
        std::vector<unsigned> vam;
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            if (!sweep_reachable(mechanism, map.grid.node(ix, iy), phis.front(), phis.back())) continue;
            map.sweepable[map.grid.index(ix, iy)] = 1;
            alive.push_back(ix);
        }
        good.assign(alive.size(), CriterionModes{ModeSet::all(), ModeSet::all(), ModeSet::all()});
        vam.assign(alive.size(), 0x7u);
        // Table 3: a single AM must satisfy the criterion at every phi; the VAM needs at
        // every phi at least one AM. A node leaves the batch once nothing can still
        // hold there (the criteria already lost there stay lost: evaluating them
        // again changes nothing).
        RowBatch row;
        for (double phi : phis) {
            row.clear();
            for (std::size_t n = 0; n < alive.size(); ++n) {
                unsigned wanted = vam[n];
                for (int c = 0; c < kWorkspaceCriterionCount; ++c) wanted |= good[n][c].empty() ? 0u : 1u << c;
                if (wanted) row.add(map.grid.node(alive[n], iy), phi, n);
            }
            if (row.size() == 0) break;
            evaluator.evaluate(row);
            for (std::size_t r = 0; r < row.size(); ++r) {
                const std::size_t n = row.tag(r);
                const CriterionModes holds = row.holds(r);
                for (int c = 0; c < kWorkspaceCriterionCount; ++c) {
                    good[n][c] = good[n][c] & holds[c];
                    if (holds[c].empty()) vam[n] &= ~(1u << c);
                }
            }
        }
        for (std::size_t n = 0; n < alive.size(); ++n) {
            const std::size_t node = map.grid.index(alive[n], iy);
            map.good_modes[node] = good[n];
            map.good_vam[node] = static_cast<std::uint8_t>(vam[n]);
        }
    });
    return map;
}

namespace {

// Felzenszwalb-Huttenlocher: d[q] = min_p ((q - p)^2 + f[p]) over one line, in place.
void distance_transform_1d(std::vector<double>& f, std::size_t n, std::size_t stride, std::size_t first,
                           std::vector<double>& values, std::vector<int>& v, std::vector<double>& z) {
    for (std::size_t q = 0; q < n; ++q) values[q] = f[first + q * stride];
    int k = 0;
    v[0] = 0;
    z[0] = -1e300;
    z[1] = 1e300;
    const auto meet = [&](int q, int p) {  // abscissa where the parabolas of q and p cross
        return ((values[q] + double(q) * q) - (values[p] + double(p) * p)) / (2.0 * (q - p));
    };
    for (int q = 1; q < static_cast<int>(n); ++q) {
        double s = meet(q, v[k]);
        while (s <= z[k]) s = meet(q, v[--k]);  // z[0] = -inf stops it at k = 0
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = 1e300;
    }
    k = 0;
    for (int q = 0; q < static_cast<int>(n); ++q) {
        while (z[k + 1] < q) ++k;
        const double d = q - v[k];
        f[first + static_cast<std::size_t>(q) * stride] = d * d + values[v[k]];
    }
}

}  // namespace

Disc largest_inscribed_disc(const PositionGrid& grid, const std::vector<std::uint8_t>& good) {
    if (good.size() != grid.size()) throw_invalid("mask", "size does not match the grid");
    // Pad with a frame of bad nodes: outside the grid counts as bad.
    const std::size_t w = static_cast<std::size_t>(grid.nx) + 2, h = static_cast<std::size_t>(grid.ny) + 2;
    const double far = 1e12;  // finite "infinity", far above any squared distance in nodes
    std::vector<double> f(w * h, 0.0);
    for (int iy = 0; iy < grid.ny; ++iy) {
        for (int ix = 0; ix < grid.nx; ++ix) {
            if (good[grid.index(ix, iy)]) f[(iy + 1) * w + ix + 1] = far;
        }
    }
    const std::size_t longest = std::max(w, h);
    std::vector<double> values(longest), z(longest + 1);
    std::vector<int> v(longest);
    for (std::size_t x = 0; x < w; ++x) distance_transform_1d(f, h, w, x, values, v, z);
    for (std::size_t y = 0; y < h; ++y) distance_transform_1d(f, w, 1, y * w, values, v, z);
    Disc disc;
    double best = 0.0;
    for (int iy = 0; iy < grid.ny; ++iy) {
        for (int ix = 0; ix < grid.nx; ++ix) {
            const double d2 = f[(iy + 1) * w + ix + 1];
            if (d2 > best) {
                best = d2;
                disc.centre = grid.node(ix, iy);
            }
        }
    }
    if (best > 0.0) {
        disc.found = true;
        // The disc reaches the nearest bad node: within about a step of the true radius
        // (the true boundary lies between that node and the last good one, and the true
        // centre within half a step of the best node; the two errors have opposite signs).
        disc.radius = grid.step * std::sqrt(best);
    }
    return disc;
}

Disc regular_dextrous_workspace(const DextrousMap& map, WorkspaceCriterion criterion, ModeChoice choice) {
    return largest_inscribed_disc(map.grid, map.good_mask(criterion, choice));
}

Disc reachability_bound(const DextrousMap& map) { return largest_inscribed_disc(map.grid, map.sweepable); }

RdwTable regular_dextrous_workspace_table(const DextrousMap& map, int threads) {
    if (threads < 1) throw_invalid("threads", "must be at least 1");
    RdwTable table;
    constexpr int jobs = kWorkspaceCriterionCount * 9 + 1;
    for_each_row(jobs, threads, {}, [&](int job) {
        if (job == jobs - 1) {
            table.reachability = reachability_bound(map);
            return;
        }
        const int c = job / 9, k = job % 9;
        const ModeChoice choice = k == 8 ? ModeChoice::vam() : ModeChoice::single(ActuatingMode::from_number(k + 1));
        table.rdw[c][k] = regular_dextrous_workspace(map, kWorkspaceCriteria[c], choice);
    });
    return table;
}

}  // namespace vam
