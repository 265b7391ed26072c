#pragma once
// Division-free pieces of kappa_F^-1 and of the transmission angle, shared by the
// per-mode functions and the all-modes evaluator (docs/conventions.md section 3), so that both decide
// validity by the same arithmetic.

#include <algorithm>
#include <array>
#include <cmath>

namespace vam::detail {

// With a_i the rows of A diag(L, L, 1) and s_i = B_ii:
// kappa_F^-1 = 3 |det A s1 s2 s3| / sqrt((sum_i |a_i|^2 prod_{j!=i} s_j^2)(sum_i s_i^2 |a_j x a_k|^2)).
inline double kappa_numerator_sq(double det, const std::array<double, 3>& s2) {
    return 9.0 * det * det * s2[0] * s2[1] * s2[2];
}

inline double kappa_denominator(const std::array<double, 3>& row_sq, const std::array<double, 3>& s2,
                                const std::array<double, 3>& cross_sq) {
    const double d1 = row_sq[0] * s2[1] * s2[2] + row_sq[1] * s2[0] * s2[2] + row_sq[2] * s2[0] * s2[1];
    const double d2 = s2[0] * cross_sq[0] + s2[1] * cross_sq[1] + s2[2] * cross_sq[2];
    return d1 * d2;
}

inline double inverse_kappa(double numerator_sq, double denominator) {
    if (!(numerator_sq > 0.0) || !(denominator > 0.0)) return 0.0;  // a singularity: never NaN
    return std::min(1.0, std::sqrt(numerator_sq / denominator));
}

// Leg i's transmission (Eqs. 10-13 by vectors). With legs j and k locked, C_i turns
// about I_i, where their force lines meet, so its velocity is perpendicular to c_i - I_i.
// With the lines as rows (d, m) of A, m = d x (p - c), their meeting point is
// I_i = p + u / D, u = m_k d_j - m_j d_k, D = d_j x d_k; scaled by D to clear the
// division,
//   w = D (c_i - p) - u,
// which also covers parallel lines (D = 0: w is along them and C_i moves perpendicular
// to them). When |w| is rounding noise against the two terms it is the difference of
// (I_i at C_i, or coincident lines), C_i cannot move: w is set to 0. The test is
// relative to P, so it does not depend on where the base frame is.
// T is double, or a vector of doubles (GCC vector extension) for several lines at once.
template <class T>
struct PointMotion {
    T x, y;  // w
    T sq;    // |w|^2
};

constexpr double kImmobileTolerance = 1e-24;  // on squares: |w| below 1e-12 of its terms

template <class T>
inline PointMotion<T> platform_point_motion(T det, T ux, T uy, T u_sq, double cx, double cy, double c_sq) {
    const T wx = det * cx - ux, wy = det * cy - uy;
    const T sq = wx * wx + wy * wy;
    const auto moves = sq > kImmobileTolerance * (det * det * c_sq + u_sq);
    return {moves ? wx : T{}, moves ? wy : T{}, moves ? sq : T{}};
}

// cos psi_i = |d_i x w| / (|d_i| |w|); 0 (psi_i = 90 degrees) when C_i cannot move.
inline double leg_cos_psi(double dx, double dy, const PointMotion<double>& w) {
    if (!(w.sq > 0.0)) return 0.0;
    const double cr = dx * w.y - dy * w.x;
    return std::min(1.0, std::abs(cr) / std::sqrt((dx * dx + dy * dy) * w.sq));
}

}  // namespace vam::detail
