// The SIMD kernel of BatchEvaluator: mode_evaluator.cpp's arithmetic with one pose per
// vector lane instead of one actuation per lane. Every expression below keeps the
// scalar code's operands and order (left to right, no fused multiply-add: this file is
// compiled with -ffp-contract=off), and +, -, *, / and sqrt are correctly rounded in
// every SIMD unit, so each lane computes the scalar evaluator's bits. Selections spell
// out std::min / std::max's operand order (their results differ from vminpd's on
// signed zeros).
//
// Highway compiles this file once per x86 (or NEON) target and dispatches at run time
// to the best one the CPU supports. Targets with sizeless vectors (SVE, RVV) are
// disabled: the kernel keeps vectors in structs.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "batch_kernel.hpp"
#include "vam/kinematics/kappa_terms.hpp"

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128 | HWY_RVV)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batch_kernel.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace vam::detail {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Leg i at the poses of the lanes; [a]: actuation a (0: alpha_i, 1: delta_i).
struct Leg {
    V dx[2], dy[2];  // force-line direction (Eq. 5: c_i - h_i)
    V d_sq[2];
    V m[2];          // d x (p - c_i)
    V row_s2[2];     // |a_i|^2 prod_{j != i} s_j^2
    V cx, cy, c_sq;  // c_i - p
    V s2;            // B_ii^2 (Eq. 6), or 1 for the A index
    V row2[2], s2b;  // row_s2 and s2 of the second index
    V ux, uy;        // B_i - A_i, for the joint limits
    V wx, wy;        // C_i - B_i
};

// A leg's force lines as a pair row reads them: lane a of the scalar code is entry a.
struct Line {
    V dx[2], dy[2], m[2];
};
Line both(const Leg& l) { return {{l.dx[0], l.dx[1]}, {l.dy[0], l.dy[1]}, {l.m[0], l.m[1]}}; }
Line fixed(const Leg& l, int a) { return {{l.dx[a], l.dx[a]}, {l.dy[a], l.dy[a]}, {l.m[a], l.m[a]}}; }

// Legs j and k opposite leg i (mode_evaluator.cpp's PairTerms).
struct Pair {
    V det[2], cross_s2[2], cross2[2];  // cross2: cross_s2 of the second index
    V wx[2], wy[2], wsq[2];  // C_i's motion with legs j and k locked (kappa.hpp)
};

Pair pair_terms(const Leg& li, const Line& j, const Line& k, V length_sq, V second_length_sq, bool second) {
    const D d;
    const V immobile = hn::Set(d, kImmobileTolerance);
    Pair p;
    for (int a = 0; a < 2; ++a) {
        const V det = j.dx[a] * k.dy[a] - j.dy[a] * k.dx[a];
        const V ux = k.m[a] * j.dx[a] - j.m[a] * k.dx[a], uy = k.m[a] * j.dy[a] - j.m[a] * k.dy[a];
        const V u_sq = ux * ux + uy * uy;
        p.det[a] = det;
        p.cross_s2[a] = li.s2 * (u_sq + length_sq * det * det);
        if (second) p.cross2[a] = li.s2b * (u_sq + second_length_sq * det * det);
        const V wx = det * li.cx - ux, wy = det * li.cy - uy;
        const V sq = wx * wx + wy * wy;
        const M moves = sq > immobile * (det * det * li.c_sq + u_sq);
        p.wx[a] = hn::IfThenElseZero(moves, wx);
        p.wy[a] = hn::IfThenElseZero(moves, wy);
        p.wsq[a] = hn::IfThenElseZero(moves, sq);
    }
    return p;
}

// std::max(0.0, v) and std::min(a, b) exactly, signed zeros included.
V max_zero(V v) { return hn::IfThenElse(v > hn::Zero(D()), v, hn::Zero(D())); }
V min_of(V a, V b) { return hn::IfThenElse(b < a, b, a); }

// Inverse kinematics (inverse_kinematics.cpp) and the leg's terms; the mask of lanes
// where the leg reaches.
M leg_terms(const BatchConstants& k, int i, V x, V y, V cphi, V sphi, Leg& l) {
    const D d;
    const V cix = hn::Set(d, k.cix[i]), ciy = hn::Set(d, k.ciy[i]);
    const V ax = hn::Set(d, k.ax[i]), ay = hn::Set(d, k.ay[i]);
    const V cx = x + cphi * cix - sphi * ciy;
    const V cy = y + sphi * cix + cphi * ciy;
    const V vx = cx - ax, vy = cy - ay;
    const V r_sq = vx * vx + vy * vy;
    const V r = hn::Sqrt(r_sq);
    const M reach = hn::And(hn::And(r > hn::Set(d, k.min_reach[i]), r <= hn::Set(d, k.max_reach[i])), r > hn::Zero(d));
    const V l1_sq = hn::Set(d, k.l1_sq[i]);
    const V inv_r_sq = hn::Set(d, 1.0) / r_sq;
    const V t = hn::Set(d, 0.5) * (hn::Set(d, k.l1_sq_minus_l2_sq[i]) + r_sq) * inv_r_sq;
    const V h = hn::Set(d, k.sign[i]) * hn::Sqrt(max_zero(l1_sq * inv_r_sq - t * t));
    const V bx = ax + t * vx - h * vy;
    const V by = ay + t * vy + h * vx;
    // mode_evaluator.cpp's leg_terms.
    l.dx[0] = cx - bx;
    l.dy[0] = cy - by;
    l.dx[1] = k.relative ? vx : bx - ax;  // parallelogram: parallel to A_iB_i
    l.dy[1] = k.relative ? vy : by - ay;
    l.cx = cx - x;
    l.cy = cy - y;
    l.c_sq = l.cx * l.cx + l.cy * l.cy;
    for (int a = 0; a < 2; ++a) {
        l.d_sq[a] = l.dx[a] * l.dx[a] + l.dy[a] * l.dy[a];
        l.m[a] = l.dy[a] * l.cx - l.dx[a] * l.cy;
    }
    const V bii = (bx - ax) * (cy - by) - (by - ay) * (cx - bx);
    l.s2 = k.use_b ? bii * bii : hn::Set(d, 1.0);
    l.s2b = k.second_use_b ? bii * bii : hn::Set(d, 1.0);
    l.ux = bx - ax;
    l.uy = by - ay;
    l.wx = l.dx[0];
    l.wy = l.dy[0];
    return reach;
}

// The one place where joint limits enter (docs/conventions.md section 7): a pose outside any limit is
// infeasible in every mode.
M within_limits(const BatchConstants& k, const Leg* legs, M feasible) {
    const D d;
    for (int n = 0; n < k.limit_count; ++n) {
        const AngleLimit& limit = k.limits[n];
        const Leg& l = legs[limit.leg];
        V vx, vy;
        switch (limit.angle) {
            case LimitedAngle::Alpha: vx = l.ux, vy = l.uy; break;
            case LimitedAngle::Elbow: vx = l.ux * l.wx + l.uy * l.wy, vy = l.ux * l.wy - l.uy * l.wx; break;
            case LimitedAngle::AbsoluteDistal: vx = l.wx, vy = l.wy; break;
            case LimitedAngle::Platform:  // q = P - C_i = -(c_i - p)
                vx = hn::Neg(l.wx * l.cx + l.wy * l.cy), vy = hn::Neg(l.wx * l.cy - l.wy * l.cx);
                break;
        }
        const V dot = vx * hn::Set(d, limit.interval.cos_mid) + vy * hn::Set(d, limit.interval.sin_mid);
        const V norm = hn::Sqrt(vx * vx + vy * vy);
        feasible = hn::And(feasible, dot >= hn::Set(d, limit.interval.cos_half) * norm);
    }
    return feasible;
}

// Per-lane results of one block, before they are spread to the outputs.
struct Accumulated {
    V valid, psi, kappa, kappa2;  // sums of mode bits
};

// kappa_F^-1 = min(1, sqrt(num / den)) > k decided by products (num > k^2 den): `ok`
// where they decide, `unsure` within a factor 1 +- 1e-12 of the threshold, where the
// value must (the two sides' rounding is a few ulps).
struct ProductDecision {
    M ok, unsure;
};
ProductDecision kappa_by_products(V num, V den, V kappa_sq, V upper, V lower) {
    const M defined = hn::And(num > hn::Zero(D()), den > hn::Zero(D()));
    const V kd = kappa_sq * den;
    return {hn::And(defined, num > kd * upper), hn::And(hn::And(defined, num <= kd * upper), num >= kd * lower)};
}

// detail::inverse_kappa: 0 at a singularity and for an unreachable pose.
V inverse_kappa(V num, V den, M reach) {
    const D d;
    const M defined = hn::And(num > hn::Zero(d), den > hn::Zero(d));
    return hn::IfThenElseZero(hn::And(reach, defined), min_of(hn::Set(d, 1.0), hn::Sqrt(num / den)));
}

// `feasible` gates validity and the criteria; `reach` the indices, which ModeEvaluator
// computes outside the joint limits too.
void modes(const BatchConstants& k, const Leg* l, M reach, M feasible, unsigned wanted, double* inv_kappa, double* cos_psi,
           std::size_t stride, Accumulated& acc) {
    const D d;
    const V length_sq = hn::Set(d, k.length_sq), length2_sq = hn::Set(d, k.second_length_sq);
    const bool second = k.second && (wanted & 8u);
    Pair p0[2], p1[2], p2[2];  // mode_evaluator.cpp's pair[0..2][a]
    for (int a = 0; a < 2; ++a) {
        p0[a] = pair_terms(l[0], fixed(l[1], a), both(l[2]), length_sq, length2_sq, second);
        p1[a] = pair_terms(l[1], fixed(l[2], a), both(l[0]), length_sq, length2_sq, second);
        p2[a] = pair_terms(l[2], both(l[0]), fixed(l[1], a), length_sq, length2_sq, second);
    }
    const V kappa_scale = hn::Set(d, k.kappa_factor) * l[0].s2 * l[1].s2 * l[2].s2;
    const V kappa_scale2 = hn::Set(d, k.second_kappa_factor) * l[0].s2b * l[1].s2b * l[2].s2b;
    const V kappa_sq = hn::Set(d, k.min_inv_kappa_sq), cos_sq = hn::Set(d, k.min_cos_psi_sq);
    const V min_inv_kappa = hn::Set(d, k.min_inv_kappa), min_cos_psi = hn::Set(d, k.min_cos_psi);
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
    const V upper = hn::Set(d, 1.0 + 1e-12), lower = hn::Set(d, 1.0 - 1e-12);
    const bool products_decide = k.min_inv_kappa_sq > 0.0 && k.min_cos_psi_sq > 0.0;
    for (int a3 = 0; a3 < 2; ++a3) {
        for (int a2 = 0; a2 < 2; ++a2) {
            const Pair &q0 = p0[a2], &q1 = p1[a3], &q2 = p2[a2];
            for (int a1 = 0; a1 < 2; ++a1) {
                const V det = l[0].m[a1] * q0.det[a3] + l[1].m[a2] * q1.det[a1] + l[2].m[a3] * q2.det[a1];
                const V num = kappa_scale * det * det;
                const V den = (l[0].row_s2[a1] + (l[1].row_s2[a2] + l[2].row_s2[a3])) *
                              (q0.cross_s2[a3] + q1.cross_s2[a1] + q2.cross_s2[a1]);
                const V cr0 = l[0].dx[a1] * q0.wy[a3] - l[0].dy[a1] * q0.wx[a3];
                const V cr1 = l[1].dx[a2] * q1.wy[a1] - l[1].dy[a2] * q1.wx[a1];
                const V cr2 = l[2].dx[a3] * q2.wy[a1] - l[2].dy[a3] * q2.wx[a1];
                const V cross_sq[3] = {cr0 * cr0, cr1 * cr1, cr2 * cr2};
                const V norm_sq[3] = {l[0].d_sq[a1] * q0.wsq[a3], l[1].d_sq[a2] * q1.wsq[a1],
                                      l[2].d_sq[a3] * q2.wsq[a1]};
                const unsigned mask = static_cast<unsigned>(a1 | (a2 << 1) | (a3 << 2));
                const V bit = hn::Set(d, k.mode_bit[mask]);
                if (wanted & 1u) {  // ModeEvaluator::valid_lanes: no division, no square root
                    M ok = hn::And(hn::And(feasible, num > zero), num > kappa_sq * den);
                    for (int i = 0; i < 3; ++i) ok = hn::And(ok, cross_sq[i] > cos_sq * norm_sq[i]);
                    acc.valid = acc.valid + hn::IfThenElseZero(ok, bit);
                }
                if (wanted & 14u) {
                    // The criteria decide on the values (CriteriaEvaluator: sqrt(num / den)
                    // > k, min_i sqrt(cross^2 / norm^2) > c). Far from a threshold the
                    // products decide the same way; only a vector with a lane within
                    // rounding of a threshold takes the divisions and square roots.
                    ProductDecision kappa = kappa_by_products(num, den, kappa_sq, upper, lower);
                    ProductDecision kappa2{hn::Not(feasible), hn::Not(feasible)};  // both empty where it counts
                    V num2 = zero, den2 = zero;
                    if (second) {
                        num2 = kappa_scale2 * det * det;
                        den2 = (l[0].row2[a1] + (l[1].row2[a2] + l[2].row2[a3])) *
                               (q0.cross2[a3] + q1.cross2[a1] + q2.cross2[a1]);
                        kappa2 = kappa_by_products(num2, den2, kappa_sq, upper, lower);
                    }
                    M psi_ok = feasible, psi_fails = hn::Not(feasible);
                    for (int i = 0; i < 3; ++i) {
                        const V cn = cos_sq * norm_sq[i];
                        psi_ok = hn::And(psi_ok, hn::And(norm_sq[i] > zero, cross_sq[i] > cn * upper));
                        psi_fails = hn::Or(psi_fails, hn::Or(hn::Not(norm_sq[i] > zero), cross_sq[i] < cn * lower));
                    }
                    const M psi_unsure = hn::AndNot(hn::Or(psi_ok, psi_fails), feasible);
                    const M unsure = hn::Or(hn::Or(kappa.unsure, psi_unsure), second ? kappa2.unsure : kappa.unsure);
                    // A zero threshold compares with 0, where a quotient's underflow
                    // could matter: the values decide then.
                    const bool exact = (wanted & 4u) || !products_decide || !hn::AllFalse(d, hn::And(feasible, unsure));
                    V ik = zero, cp = zero;
                    if (exact) {  // detail::inverse_kappa and ModeEvaluator's indices_of
                        ik = inverse_kappa(num, den, reach);
                        V worst = one;
                        for (int i = 0; i < 3; ++i) {
                            const M moves = norm_sq[i] > zero;
                            worst = min_of(worst, hn::IfThenElseZero(moves, cross_sq[i] / norm_sq[i]));
                        }
                        cp = hn::IfThenElseZero(reach, hn::Sqrt(worst));
                        kappa.ok = ik > min_inv_kappa;
                        psi_ok = cp > min_cos_psi;
                        if (second) kappa2.ok = inverse_kappa(num2, den2, reach) > min_inv_kappa;
                    }
                    if (wanted & 2u) {
                        acc.psi = acc.psi + hn::IfThenElseZero(hn::And(feasible, psi_ok), bit);
                        acc.kappa = acc.kappa + hn::IfThenElseZero(hn::And(feasible, kappa.ok), bit);
                    }
                    if (second) acc.kappa2 = acc.kappa2 + hn::IfThenElseZero(hn::And(feasible, kappa2.ok), bit);
                    if (wanted & 4u) {
                        const std::size_t row = static_cast<std::size_t>(ActuatingMode::mask_to_number(mask) - 1) * stride;
                        hn::StoreU(ik, d, inv_kappa + row);
                        hn::StoreU(cp, d, cos_psi + row);
                    }
                }
            }
        }
    }
}

// One vector of poses: inputs readable for a full vector, outputs from `first` on,
// `lanes` of them, the indices (a full vector per mode) at `inv_kappa`, `cos_psi`.
struct BlockInput {
    const double *x, *y, *cos_phi, *sin_phi;
};

void block(const BatchConstants& k, const BlockInput& in, const BatchSpan& s, std::size_t first, std::size_t lanes,
           double* inv_kappa, double* cos_psi, std::size_t stride) {
    const D d;
    const V x = hn::LoadU(d, in.x), y = hn::LoadU(d, in.y);
    const V cphi = hn::LoadU(d, in.cos_phi), sphi = hn::LoadU(d, in.sin_phi);
    Leg legs[3];
    M reach = leg_terms(k, 0, x, y, cphi, sphi, legs[0]);
    for (int i = 1; i < 3; ++i) reach = hn::And(reach, leg_terms(k, i, x, y, cphi, sphi, legs[i]));
    for (int i = 0; i < 3; ++i) {
        const Leg &lj = legs[(i + 1) % 3], &lk = legs[(i + 2) % 3];
        for (int a = 0; a < 2; ++a) {
            legs[i].row_s2[a] = (hn::Set(d, k.length_sq) * legs[i].d_sq[a] + legs[i].m[a] * legs[i].m[a]) * (lj.s2 * lk.s2);
            if (k.second) {
                legs[i].row2[a] =
                    (hn::Set(d, k.second_length_sq) * legs[i].d_sq[a] + legs[i].m[a] * legs[i].m[a]) * (lj.s2b * lk.s2b);
            }
        }
    }
    const M feasible = within_limits(k, legs, reach);
    Accumulated acc{hn::Zero(d), hn::Zero(d), hn::Zero(d), hn::Zero(d)};
    if (!hn::AllFalse(d, feasible) || (s.wanted & 4u)) {
        modes(k, legs, reach, feasible, s.wanted, inv_kappa, cos_psi, stride, acc);
    }
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
    HWY_ALIGN double f[kMax], v[kMax], p[kMax], q[kMax], q2[kMax];
    hn::Store(hn::IfThenElseZero(feasible, hn::Set(d, 1.0)), d, f);
    hn::Store(acc.valid, d, v);
    hn::Store(acc.psi, d, p);
    hn::Store(acc.kappa, d, q);
    hn::Store(acc.kappa2, d, q2);
    for (std::size_t n = 0; n < lanes; ++n) {
        s.feasible[first + n] = static_cast<std::uint8_t>(f[n]);
        if (s.wanted & 1u) s.valid[first + n] = ModeSet(static_cast<std::uint8_t>(v[n]));
        if (s.wanted & 2u) {
            s.psi_holds[first + n] = ModeSet(static_cast<std::uint8_t>(p[n]));
            s.kappa_holds[first + n] = ModeSet(static_cast<std::uint8_t>(q[n]));
        }
        if (s.wanted & 8u) s.second_kappa_holds[first + n] = ModeSet(static_cast<std::uint8_t>(q2[n]));
    }
}

}  // namespace

void EvaluateSpan(const BatchConstants& k, const BatchSpan& s) {
    const D d;
    const std::size_t n = hn::Lanes(d);
    const bool indices = (s.wanted & 4u) != 0;
    std::size_t i = 0;
    for (; i + n <= s.count; i += n) {
        const BlockInput in{s.x + i, s.y + i, s.cos_phi + i, s.sin_phi + i};
        block(k, in, s, i, n, indices ? s.inv_kappa + i : nullptr, indices ? s.cos_psi + i : nullptr, s.stride);
    }
    if (i == s.count) return;
    // The tail: the last poses, padded by repeating the last one, through local buffers.
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
    HWY_ALIGN double x[kMax], y[kMax], c[kMax], sn[kMax], ik[8 * kMax], cp[8 * kMax];
    const std::size_t rem = s.count - i;
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t from = i + std::min(j, rem - 1);
        x[j] = s.x[from], y[j] = s.y[from], c[j] = s.cos_phi[from], sn[j] = s.sin_phi[from];
    }
    block(k, BlockInput{x, y, c, sn}, s, i, rem, ik, cp, n);
    if (indices) {
        for (std::size_t m = 0; m < 8; ++m) {
            for (std::size_t j = 0; j < rem; ++j) {
                s.inv_kappa[m * s.stride + i + j] = ik[m * n + j];
                s.cos_psi[m * s.stride + i + j] = cp[m * n + j];
            }
        }
    }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vam::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vam::detail {

HWY_EXPORT(EvaluateSpan);
HWY_EXPORT(TargetName);

void evaluate_batch_kernel(const BatchConstants& constants, const BatchSpan& span) {
    HWY_DYNAMIC_DISPATCH(EvaluateSpan)(constants, span);
}

const char* batch_kernel_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace vam::detail
#endif
