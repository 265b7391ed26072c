// All eight actuating modes at one pose (docs/conventions.md section 3). The modes share most of the
// work: each leg has only two A rows (Eq. 5), one |B_ii| (Eq. 6) and two force lines,
// and each pair of legs only four combinations of them. Those are computed once per
// pose; a mode then costs about thirty flops, with no division or square root.
//
// Notation: leg i, actuation a (0: alpha_i, 1: delta_i); the legs opposite leg i are
// j = i+1 and k = i+2 (mod 3). With a_i = (L d_i, m_i) the rows of A diag(L, L, 1),
// d_i the force-line direction and m_i = d_i x (p - c_i):
//   det A / L^2       = sum_i m_i (d_j x d_k)             (expanded along m)
//   |a_j x a_k|^2/L^2 = |u_i|^2 + L^2 (d_j x d_k)^2,      u_i = m_k d_j - m_j d_k,
// and u_i / (d_j x d_k) is I_i - p, where the force lines of j and k meet: the same
// numbers give psi_i (kappa.hpp, platform_point_motion).
//
// Data layout: leg[0..2] are legs 1-3, a1, a2, a3 their actuations. Two SIMD lanes
// hold a leg's two actuations, and pair terms keep one leg's actuation fixed and the
// other's in the lanes, arranged so that the two modes differing only in a1 (the lane)
// are evaluated together: a pose is four two-lane mode evaluations, with no
// data-dependent branch after the inverse kinematics. GCC's vector extension lowers to
// SSE2 (every x86-64) and to scalar code elsewhere; without -ffp-contract the results
// are the same bits on every machine.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/kappa_terms.hpp"

namespace vam {
namespace {

typedef double Lanes __attribute__((vector_size(16)));  // [alpha, delta] of one leg

Lanes broadcast(double x) { return Lanes{x, x}; }

// Leg i at one pose.
struct LegTerms {
    Lanes dx, dy;   // force-line direction (Eq. 5: c_i - h_i)
    Lanes d_sq;
    Lanes m;        // d x (p - c_i)
    Lanes row_s2;   // |a_i|^2 prod_{j != i} s_j^2: the terms of kappa's first sum
    double cx, cy;  // c_i - p
    double c_sq;
    double s2;      // B_ii^2 (Eq. 6), or 1 for the A index
};

// A leg's force lines as the pair terms read them: both actuations, or one in both lanes.
struct LineLanes {
    Lanes dx, dy, m;
};
LineLanes both(const LegTerms& l) { return {l.dx, l.dy, l.m}; }
LineLanes fixed(const LegTerms& l, int a) { return {broadcast(l.dx[a]), broadcast(l.dy[a]), broadcast(l.m[a])}; }

// Legs j and k opposite leg i.
struct PairTerms {
    Lanes det;       // d_j x d_k: the cofactor of m_i in det A / L^2
    Lanes cross_s2;  // s_i^2 |a_j x a_k|^2 / L^2: the terms of kappa's second sum
    detail::PointMotion<Lanes> w;  // C_i's motion with legs j and k locked
};

// pair[0][a2]: a2 fixed, a3 in the lanes; pair[1][a3]: a3 fixed, a1 in the lanes;
// pair[2][a2]: a2 fixed, a1 in the lanes.
struct PoseTerms {
    LegTerms leg[3];
    PairTerms pair[3][2];
    double kappa_scale;  // 9 L^2 prod s_i^2: kappa's numerator is kappa_scale det^2
};

// Two modes: a2 and a3 fixed, a1 in the lanes.
struct ModeLanes {
    Lanes num, den;     // kappa_F^-1^2 = num / den
    Lanes cross_sq[3];  // cos^2 psi_i = cross_sq / norm_sq
    Lanes norm_sq[3];   // |d_i|^2 |w_i|^2, 0 when C_i cannot move
};

struct Settings {
    double length_sq;
    bool use_b;     // the J index divides by B; the A index does not
    bool relative;  // drive model of the delta force line
};

Settings settings_of(const ModeEvaluator& e) {
    const double l = e.normalizing_length();
    return {l * l, e.options().index == ConditionIndex::J, e.mechanism().geometry().drive == DriveModel::Relative};
}

void leg_terms(const Posture& q, int i, const Settings& s, LegTerms& out) {
    const Vec2 &a = q.a[i], &b = q.b[i], &c = q.c[i];
    const Vec2 delta = s.relative ? Vec2(c - a) : Vec2(b - a);  // parallelogram: parallel to A_iB_i
    out.dx = Lanes{c.x() - b.x(), delta.x()};
    out.dy = Lanes{c.y() - b.y(), delta.y()};
    out.cx = c.x() - q.p.x();
    out.cy = c.y() - q.p.y();
    out.c_sq = out.cx * out.cx + out.cy * out.cy;
    out.d_sq = out.dx * out.dx + out.dy * out.dy;
    out.m = out.dy * out.cx - out.dx * out.cy;
    // B_ii = +-(b_i - a_i) x (c_i - b_i); the sign, which the actuation sets, drops out.
    const double bii = (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
    out.s2 = s.use_b ? bii * bii : 1.0;
}

void all_leg_terms(const Posture& q, const Settings& s, PoseTerms& t) {
    for (int i = 0; i < 3; ++i) leg_terms(q, i, s, t.leg[i]);
    for (int i = 0; i < 3; ++i) {
        LegTerms& l = t.leg[i];
        l.row_s2 = (s.length_sq * l.d_sq + l.m * l.m) * (t.leg[(i + 1) % 3].s2 * t.leg[(i + 2) % 3].s2);
    }
    t.kappa_scale = 9.0 * s.length_sq * t.leg[0].s2 * t.leg[1].s2 * t.leg[2].s2;
}

PairTerms pair_terms(const LegTerms& li, const LineLanes& j, const LineLanes& k, double length_sq) {
    PairTerms p;
    p.det = j.dx * k.dy - j.dy * k.dx;
    const Lanes ux = k.m * j.dx - j.m * k.dx, uy = k.m * j.dy - j.m * k.dy;
    const Lanes u_sq = ux * ux + uy * uy;
    p.cross_s2 = li.s2 * (u_sq + length_sq * p.det * p.det);
    p.w = detail::platform_point_motion(p.det, ux, uy, u_sq, li.cx, li.cy, li.c_sq);
    return p;
}

// The pair rows that the two modes (a_1 in the lanes, a2, a3) read.
void pair_rows(PoseTerms& t, int a2, int a3, double length_sq) {
    const LegTerms* l = t.leg;
    t.pair[0][a2] = pair_terms(l[0], fixed(l[1], a2), both(l[2]), length_sq);
    t.pair[1][a3] = pair_terms(l[1], fixed(l[2], a3), both(l[0]), length_sq);
    t.pair[2][a2] = pair_terms(l[2], both(l[0]), fixed(l[1], a2), length_sq);
}

// Every mode's terms at once: the legs, then the pair rows of (a2, a3) = (0, 0) and
// (1, 1), which between them cover all four combinations mode_lanes() reads.
void all_mode_terms(const Posture& q, const Settings& s, PoseTerms& t) {
    all_leg_terms(q, s, t);
    pair_rows(t, 0, 0, s.length_sq);
    pair_rows(t, 1, 1, s.length_sq);
}

ModeLanes mode_lanes(const PoseTerms& t, int a2, int a3) {
    const LegTerms &l0 = t.leg[0], &l1 = t.leg[1], &l2 = t.leg[2];
    const PairTerms &p0 = t.pair[0][a2], &p1 = t.pair[1][a3], &p2 = t.pair[2][a2];
    // Pair 0 has both of its legs fixed here: lane a3 of its row, in both lanes.
    const double det0 = p0.det[a3], wx0 = p0.w.x[a3], wy0 = p0.w.y[a3];
    ModeLanes r;
    const Lanes det = l0.m * det0 + l1.m[a2] * p1.det + l2.m[a3] * p2.det;
    r.num = t.kappa_scale * det * det;
    r.den = (l0.row_s2 + (l1.row_s2[a2] + l2.row_s2[a3])) * (p0.cross_s2[a3] + p1.cross_s2 + p2.cross_s2);
    const Lanes cr0 = l0.dx * wy0 - l0.dy * wx0;
    const Lanes cr1 = l1.dx[a2] * p1.w.y - l1.dy[a2] * p1.w.x;
    const Lanes cr2 = l2.dx[a3] * p2.w.y - l2.dy[a3] * p2.w.x;
    r.cross_sq[0] = cr0 * cr0;
    r.cross_sq[1] = cr1 * cr1;
    r.cross_sq[2] = cr2 * cr2;
    r.norm_sq[0] = l0.d_sq * p0.w.sq[a3];
    r.norm_sq[1] = l1.d_sq[a2] * p1.w.sq;
    r.norm_sq[2] = l2.d_sq[a3] * p2.w.sq;
    return r;
}

// kappa_F^-1 > k <=> num > k^2 den and num > 0; cos psi_i > c <=> cr^2 > c^2 |d|^2 |w|^2
// (which fails when C_i cannot move: w is 0 then). Bit a: the mode with a_1 = a.
unsigned valid_lanes(const ModeLanes& m, double kappa_sq, double cos_sq) {
    const auto ok = (m.num > 0.0) & (m.num > kappa_sq * m.den) & (m.cross_sq[0] > cos_sq * m.norm_sq[0]) &
                    (m.cross_sq[1] > cos_sq * m.norm_sq[1]) & (m.cross_sq[2] > cos_sq * m.norm_sq[2]);
    return static_cast<unsigned>((ok[0] & 1) | (ok[1] & 2));  // lanes are 0 or all ones
}

ModeIndices indices_of(const ModeLanes& m, int lane, bool valid) {
    ModeIndices r;
    r.inv_kappa = detail::inverse_kappa(m.num[lane], m.den[lane]);
    double worst = 1.0;  // cos^2 of the worst leg: one square root for the three
    for (int i = 0; i < 3; ++i) {
        const double n = m.norm_sq[i][lane];
        worst = std::min(worst, n > 0.0 ? m.cross_sq[i][lane] / n : 0.0);
    }
    r.cos_psi = std::sqrt(worst);
    r.valid = valid;
    return r;
}

unsigned mode_mask(int a1, int a2, int a3) { return static_cast<unsigned>(a1 | (a2 << 1) | (a3 << 2)); }

// Bit m set for mask m -> the ModeSet (bit number - 1), from the one mapping function.
std::uint8_t to_mode_set(unsigned mask_bits) {
    static const std::array<std::uint8_t, 256> table = [] {
        std::array<std::uint8_t, 256> t{};
        for (unsigned bits = 0; bits < 256; ++bits) {
            for (unsigned m = 0; m < 8; ++m) {
                if ((bits >> m) & 1u) t[bits] |= static_cast<std::uint8_t>(1u << (ActuatingMode::mask_to_number(m) - 1));
            }
        }
        return t;
    }();
    return table[mask_bits & 0xFFu];
}

}  // namespace

ModeEvaluator::ModeEvaluator(const Mechanism& mechanism, const IndexOptions& options, const Thresholds& thresholds,
                             std::shared_ptr<const Scene> scene, const Eigen::Vector3d& static_wrench,
                             double torque_bound)
    : mechanism_(mechanism), options_(options), thresholds_(thresholds) {
    options_.validate();
    thresholds_.validate();
    length_ = options_.length(mechanism_);
    min_inv_kappa_sq_ = thresholds_.min_inv_kappa * thresholds_.min_inv_kappa;
    min_cos_psi_ = thresholds_.max_psi_deg >= 90.0 ? 0.0 : std::cos(deg_to_rad(thresholds_.max_psi_deg));
    min_cos_psi_sq_ = min_cos_psi_ * min_cos_psi_;
    // Without limits and scene there is nothing to build: the evaluator stays as it was.
    if (scene || !mechanism_.geometry().joint_limits.empty())
        feasibility_ = std::make_shared<const Feasibility>(mechanism_, std::move(scene));
    torque_limit_ = StaticTorqueLimit::of(mechanism_, static_wrench, torque_bound);
    // Without a load every static torque is 0: the criterion then leaves the indices' verdict.
    if (torque_limit_ && torque_limit_->loaded()) criteria_.push_back(torque_limit_);
}

ModeEvaluator ModeEvaluator::with_criterion(std::shared_ptr<const ModeCriterion> criterion) const {
    if (!criterion) throw_invalid("criterion", "must not be null");
    ModeEvaluator copy = *this;
    copy.criteria_.push_back(std::move(criterion));
    return copy;
}

std::uint8_t ModeEvaluator::criteria_filter(const Pose& pose, std::uint8_t bits) const {
    for (const auto& c : criteria_) {
        if (bits == 0) break;
        bits = static_cast<std::uint8_t>(bits & c->within_modes(pose));
    }
    return bits;
}

void ModeEvaluator::evaluate(const Pose& pose, PoseEvaluation& out) const {
    Posture q;
    out.valid = ModeSet{};
    out.reachable = inverse_kinematics(mechanism_, pose, q);
    if (!out.reachable) {
        out.within_limits = out.collision_free = false;
        for (auto& m : out.modes) m = ModeIndices{};
        if (torque_limit_)
            for (auto& m : out.modes) m.static_torque_ratio = std::numeric_limits<double>::infinity();
        return;
    }
    out.within_limits = out.collision_free = true;
    if (feasibility_) {
        out.within_limits = feasibility_->within_limits(q);
        out.collision_free = feasibility_->collision_free(q);
    }
    const bool feasible = out.within_limits && out.collision_free;
    const Settings s = settings_of(*this);
    PoseTerms t;
    all_mode_terms(q, s, t);
    unsigned mask_bits = 0;
    for (int a3 = 0; a3 < 2; ++a3) {
        for (int a2 = 0; a2 < 2; ++a2) {
            const ModeLanes m = mode_lanes(t, a2, a3);
            const unsigned valid = valid_lanes(m, min_inv_kappa_sq_, min_cos_psi_sq_);
            mask_bits |= valid << mode_mask(0, a2, a3);
            for (int a1 = 0; a1 < 2; ++a1) {
                out.modes[ActuatingMode::mask_to_number(mode_mask(a1, a2, a3)) - 1] =
                    indices_of(m, a1, feasible && ((valid >> a1) & 1u));
            }
        }
    }
    out.valid = feasible ? ModeSet(to_mode_set(mask_bits)) : ModeSet{};
    if (torque_limit_ || !criteria_.empty()) apply_criteria(pose, out);
}

// The torque ratios are reported whether or not the mechanism is loaded; the criteria
// (the torque limit among them when loaded) then decide validity, the torque limit from
// the ratios already computed.
void ModeEvaluator::apply_criteria(const Pose& pose, PoseEvaluation& out) const {
    if (torque_limit_) {
        const std::array<double, 8> ratio = torque_limit_->ratios(pose);
        for (int n = 0; n < 8; ++n) {
            ModeIndices& m = out.modes[n];
            m.static_torque_ratio = ratio[n];
            if (torque_limit_->loaded() && !torque_limit_->passes(ratio[n])) m.valid = false;
        }
    }
    std::uint8_t bits = 0;
    for (int n = 0; n < 8; ++n) bits |= static_cast<std::uint8_t>((out.modes[n].valid ? 1u : 0u) << n);
    for (const auto& c : criteria_) {
        if (bits == 0) break;
        if (c.get() != torque_limit_.get()) bits = static_cast<std::uint8_t>(bits & c->within_modes(pose));
    }
    for (int n = 0; n < 8; ++n) out.modes[n].valid = ((bits >> n) & 1u) != 0;
    out.valid = ModeSet(bits);
}

ModeSet ModeEvaluator::valid_modes(const Pose& pose) const { return valid_modes(pose, true) & allowed_; }
ModeSet ModeEvaluator::index_valid_modes(const Pose& pose) const { return valid_modes(pose, false) & allowed_; }
bool ModeEvaluator::is_valid(const Pose& pose, ActuatingMode mode) const {
    return allowed_.contains(mode) && is_valid(pose, mode, true);
}
bool ModeEvaluator::index_valid(const Pose& pose, ActuatingMode mode) const {
    return allowed_.contains(mode) && is_valid(pose, mode, false);
}

ModeEvaluator ModeEvaluator::restricted_to(ModeSet modes) const {
    ModeEvaluator copy = *this;
    copy.allowed_ = modes;
    return copy;
}

ModeSet ModeEvaluator::valid_modes(const Pose& pose, bool feasibility) const {
    Posture q;
    if (!inverse_kinematics(mechanism_, pose, q)) return ModeSet{};
    if (feasibility && feasibility_ && !feasibility_->feasible(q)) return ModeSet{};  // once, before the eight modes
    const Settings s = settings_of(*this);
    PoseTerms t;
    all_mode_terms(q, s, t);
    unsigned mask_bits = 0;
    for (int a3 = 0; a3 < 2; ++a3) {
        for (int a2 = 0; a2 < 2; ++a2) {
            mask_bits |= valid_lanes(mode_lanes(t, a2, a3), min_inv_kappa_sq_, min_cos_psi_sq_) << mode_mask(0, a2, a3);
        }
    }
    if (criteria_.empty()) return ModeSet(to_mode_set(mask_bits));
    // The criteria are asked only about the modes the indices and the allowed set leave.
    return ModeSet(criteria_filter(pose, static_cast<std::uint8_t>(to_mode_set(mask_bits) & allowed_.bits())));
}

// One mode costs one of the four two-lane evaluations: the other lane comes for free.
ModeIndices ModeEvaluator::evaluate(const Pose& pose, ActuatingMode mode) const {
    Posture q;
    if (!inverse_kinematics(mechanism_, pose, q)) return ModeIndices{};
    const Settings s = settings_of(*this);
    const int a1 = mode.drives_delta(0), a2 = mode.drives_delta(1), a3 = mode.drives_delta(2);
    PoseTerms t;
    all_leg_terms(q, s, t);
    pair_rows(t, a2, a3, s.length_sq);
    const ModeLanes m = mode_lanes(t, a2, a3);
    const bool within = !feasibility_ || feasibility_->feasible(q);
    ModeIndices r = indices_of(m, a1, within && ((valid_lanes(m, min_inv_kappa_sq_, min_cos_psi_sq_) >> a1) & 1u));
    if (torque_limit_) {
        r.static_torque_ratio = torque_limit_->ratios(pose)[mode.number() - 1];
        if (torque_limit_->loaded() && !torque_limit_->passes(r.static_torque_ratio)) r.valid = false;
    }
    const auto bit = static_cast<std::uint8_t>(1u << (mode.number() - 1));
    for (const auto& c : criteria_) {
        if (!r.valid) break;
        if (c.get() != torque_limit_.get() && !(c->within_modes(pose) & bit)) r.valid = false;
    }
    return r;
}

bool ModeEvaluator::is_valid(const Pose& pose, ActuatingMode mode, bool feasibility) const {
    Posture q;
    if (!inverse_kinematics(mechanism_, pose, q)) return false;
    if (feasibility && feasibility_ && !feasibility_->feasible(q)) return false;
    const Settings s = settings_of(*this);
    const int a1 = mode.drives_delta(0), a2 = mode.drives_delta(1), a3 = mode.drives_delta(2);
    PoseTerms t;
    all_leg_terms(q, s, t);
    pair_rows(t, a2, a3, s.length_sq);
    if (!((valid_lanes(mode_lanes(t, a2, a3), min_inv_kappa_sq_, min_cos_psi_sq_) >> a1) & 1u)) return false;
    if (criteria_.empty()) return true;
    const auto bit = static_cast<std::uint8_t>(1u << (mode.number() - 1));
    return criteria_filter(pose, bit) != 0;
}

}  // namespace vam
