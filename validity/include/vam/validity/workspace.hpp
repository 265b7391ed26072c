#pragma once
// Workspace analysis of the paper's section 3: the area ratios of Table 2 at a fixed
// orientation, and the regular dextrous workspace (RDW) of Table 3 over an orientation
// range, with the per-position maps behind Figures 3 and 4.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vam/validity/mode_evaluator.hpp"

namespace vam {

/// A criterion of Tables 2 and 3, each taken alone (plus reachability):
/// Psi: psi < max_psi (Eq. 14); KappaJ: kappa_F^-1 of the J index > min_inv_kappa;
/// KappaA: kappa_F^-1 of the A index > min_inv_kappa (docs/conventions.md section 3).
enum class WorkspaceCriterion : int { Psi = 0, KappaJ = 1, KappaA = 2 };
constexpr int kWorkspaceCriterionCount = 3;
constexpr std::array<WorkspaceCriterion, 3> kWorkspaceCriteria{
    {WorkspaceCriterion::Psi, WorkspaceCriterion::KappaJ, WorkspaceCriterion::KappaA}};
/// "psi", "kappa_J", "kappa_A" (the JSON keys of `vam workspace`).
std::string to_string(WorkspaceCriterion criterion);

/// One actuating mode, or the VAM, which may use any of the eight at each pose.
class ModeChoice {
public:
    static ModeChoice single(ActuatingMode mode) { return ModeChoice(false, mode); }
    static ModeChoice vam() { return ModeChoice(true, ActuatingMode{}); }
    bool is_vam() const noexcept { return vam_; }
    ActuatingMode mode() const noexcept { return mode_; }  ///< meaningless for the VAM
    /// "1".."8" or "VAM".
    std::string label() const;

private:
    ModeChoice(bool vam, ActuatingMode mode) : vam_(vam), mode_(mode) {}
    bool vam_;
    ActuatingMode mode_;
};

/// A uniform grid of positions with square cells: node (i, j) is origin + step (i, j),
/// and stands for the square cell of side `step` around it.
struct PositionGrid {
    Vec2 origin{0.0, 0.0};
    double step = 1.0;
    int nx = 0, ny = 0;

    /// `n` nodes along the longer side of `box` (both ends included), the same step
    /// along the other side, centred on the box. Throws vam::Error unless
    /// kMinGridSize <= n <= kMaxGridSize.
    static PositionGrid covering(const Box2& box, int n);
    static constexpr int kMinGridSize = 10;
    static constexpr int kMaxGridSize = 4001;  ///< memory guard (16 M nodes)

    std::size_t size() const noexcept { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
    std::size_t index(int ix, int iy) const noexcept {
        return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
    }
    Vec2 node(int ix, int iy) const noexcept { return origin + step * Vec2(ix, iy); }
    Box2 bounds() const;  ///< the union of the cells
    double cell_area() const noexcept { return step * step; }
};

/// Everything the analysis needs besides the mechanism.
struct WorkspaceOptions {
    Thresholds thresholds;
    double kappa_j_length = 0.0;  ///< normalising length of the J index; 0: rho
    double kappa_a_length = 0.0;  ///< normalising length of the A index; 0: kDefaultDirectLength
    int grid = 401;               ///< nodes along the longer side of the box
    int threads = 2;
    /// Called with the fraction done, from the calling thread only; may be empty.
    std::function<void(double)> progress;

    void validate() const;  ///< throws vam::Error naming the bad field
    IndexOptions index_options(WorkspaceCriterion criterion) const;  ///< J or A with its length
};

/// Per criterion, the set of modes in which it holds.
using CriterionModes = std::array<ModeSet, kWorkspaceCriterionCount>;

/// The three criteria at one pose from one evaluation per index: the J evaluator gives
/// psi and kappa_J (psi does not depend on the index), the A evaluator kappa_A.
/// Thread-safe (const), allocates nothing.
class CriteriaEvaluator {
public:
    CriteriaEvaluator(const Mechanism& mechanism, const WorkspaceOptions& options);
    /// Evaluates only the indices needed by the criteria in `wanted` (bit c for
    /// criterion c); the others come back empty.
    CriterionModes evaluate(const Pose& pose, unsigned wanted = 0x7u) const;
    const ModeEvaluator& j_evaluator() const noexcept { return j_; }
    const ModeEvaluator& a_evaluator() const noexcept { return a_; }

private:
    ModeEvaluator j_, a_;
    double min_inv_kappa_, min_cos_psi_;
};

/// The criteria at every node of a grid at one orientation (Table 2).
struct WorkspaceSlice {
    PositionGrid grid;
    double phi = 0.0;  ///< radians
    std::vector<CriterionModes> holds;  ///< per node

    /// Area where `criterion` holds in at least one mode of `modes`.
    double area(WorkspaceCriterion criterion, ModeSet modes) const;
    /// Table 2: for mode n (index n-1), 100 * area(criterion, {n}) / area(criterion, all).
    /// 0 when the criterion holds nowhere.
    std::array<double, 8> area_ratio_percent(WorkspaceCriterion criterion) const;
};

/// Grid of `options.grid` nodes over Mechanism::reachable_box(phi).
WorkspaceSlice compute_workspace_slice(const Mechanism& mechanism, double phi, const WorkspaceOptions& options);

/// The orientation range of Table 3, in degrees; samples at lo, lo + step, ... and hi.
struct OrientationSweep {
    double lo_deg = 5.0;
    double hi_deg = 25.0;
    double step_deg = 1.0;

    void validate() const;  ///< finite, lo <= hi, 0 < step, at most 10000 samples
    std::vector<double> samples_rad() const;
};

/// True when phi can sweep [phi_lo, phi_hi] (radians) continuously at position p with
/// every leg reachable (docs/conventions.md section 1). Exact: |A_iC_i|^2 is a sinusoid in phi.
bool sweep_reachable(const Mechanism& mechanism, const Vec2& p, double phi_lo, double phi_hi);

/// Per node of a grid, what Figures 3 and 4 shade: whether phi can sweep the range, and
/// per criterion the modes in which it holds at every sampled phi, and whether at every
/// sampled phi it holds in at least one mode (the VAM).
struct DextrousMap {
    PositionGrid grid;
    OrientationSweep sweep;
    std::vector<std::uint8_t> sweepable;     ///< per node, 0/1
    std::vector<CriterionModes> good_modes;  ///< per node
    std::vector<std::uint8_t> good_vam;      ///< per node, bit c for criterion c

    enum class Shade : std::uint8_t { CannotSweep = 0, FailsSomewhere = 1, Good = 2 };
    Shade shade(std::size_t node, WorkspaceCriterion criterion, ModeChoice choice) const;
    /// Per node, 1 where the shade is Good.
    std::vector<std::uint8_t> good_mask(WorkspaceCriterion criterion, ModeChoice choice) const;
};

/// Grid of `options.grid` nodes over the union of Mechanism::reachable_box(phi) for the
/// sampled phi.
DextrousMap compute_dextrous_map(const Mechanism& mechanism, const OrientationSweep& sweep,
                                 const WorkspaceOptions& options);

/// A disc of positions; found is false (radius 0) when no node qualifies.
struct Disc {
    Vec2 centre{0.0, 0.0};
    double radius = 0.0;
    bool found = false;
};

/// Largest disc centred on a node and containing no bad node (mask 0) in its interior,
/// the outside of the grid counting as bad: exact squared Euclidean distance transform
/// of the bad nodes (Felzenszwalb-Huttenlocher); radius = step * (distance in nodes to
/// the nearest bad node), centre the first node (row-major from the lowest y) of
/// greatest distance. Accurate to about one step.
Disc largest_inscribed_disc(const PositionGrid& grid, const std::vector<std::uint8_t>& good);

/// Table 3: the RDW of a mode or of the VAM for one criterion.
Disc regular_dextrous_workspace(const DextrousMap& map, WorkspaceCriterion criterion, ModeChoice choice);
/// The largest disc in which phi can sweep the range at all; it bounds every RDW.
Disc reachability_bound(const DextrousMap& map);

/// Table 3 in full: rdw[c][n - 1] for mode n, rdw[c][8] for the VAM, criterion c.
struct RdwTable {
    std::array<std::array<Disc, 9>, kWorkspaceCriterionCount> rdw{};
    Disc reachability;
    const Disc& at(WorkspaceCriterion criterion, ModeChoice choice) const {
        return rdw[static_cast<int>(criterion)][choice.is_vam() ? 8 : choice.mode().number() - 1];
    }
};
/// Every disc of Table 3 and the reachability bound, spread over `threads` threads.
RdwTable regular_dextrous_workspace_table(const DextrousMap& map, int threads = 2);

}  // namespace vam
