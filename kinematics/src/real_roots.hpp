#pragma once
// Real roots of a real polynomial of low degree on an interval, by isolation: the roots
// of p' cut the interval into pieces on which p is monotone, so each piece holds at
// most one root, bracketed by a sign change and found by Newton's method safeguarded by
// bisection. The roots of p' come the same way from p'', down to a quadratic.
// The critical points are reported with p there: where |p| is within the error of the
// coefficients, a double root (or two roots closer than they can separate), for the
// caller to check.

#include <algorithm>
#include <cmath>

namespace vam::detail {

constexpr int kMaxRootDegree = 6;

/// p(x) by Horner's rule.
inline double horner(const double* c, int n, double x) {
    double p = c[n];
    for (int k = n - 1; k >= 0; --k) p = p * x + c[k];
    return p;
}

/// The root of p in (a, b), where p(a) < 0 < p(b) or p(a) > 0 > p(b): Newton's method
/// safeguarded by bisection (a Newton step that would leave the bracket or fails to
/// halve the previous step is replaced by a bisection), until a step is below
/// `tolerance` relative to max(1, |x|).
inline double bracketed_root(const double* c, int n, double a, double b, bool a_negative, double tolerance) {
    double x = 0.5 * (a + b), dx_old = b - a, dx = dx_old;
    for (int it = 0; it < 200; ++it) {
        double p = c[n], dp = 0.0;  // p(x) and p'(x) by Horner's rule
        for (int k = n - 1; k >= 0; --k) {
            dp = dp * x + p;
            p = p * x + c[k];
        }
        if (p == 0.0) return x;
        if ((p < 0.0) == a_negative) a = x;
        else b = x;
        if (((x - b) * dp - p) * ((x - a) * dp - p) > 0.0 || std::abs(2.0 * p) > std::abs(dx_old * dp)) {
            dx_old = dx;
            dx = 0.5 * (b - a);
            x = a + dx;
        } else {
            dx_old = dx;
            dx = p / dp;
            x -= dx;
        }
        if (std::abs(dx) <= tolerance * std::max(1.0, std::abs(x))) return x;
    }
    return x;
}

/// Narrows an outer piece of (lo, hi) beyond the last critical point, where p is
/// monotone: steps outward from `from`, each step four times the last, until p changes
/// sign or `to` is reached. Returns the bracket's far end.
inline double outer_bracket(const double* c, int n, double from, double value_from, double to) {
    const double dir = to > from ? 1.0 : -1.0;
    for (double step = 1.0;; step *= 4.0) {
        const double x = from + dir * step;
        if ((dir > 0.0) ? x >= to : x <= to) return to;
        const double p = horner(c, n, x);
        if ((p < 0.0) != (value_from < 0.0) || p == 0.0) return x;
    }
}

/// The real roots of c[0] + c[1] x + ... + c[n] x^n (c[n] != 0, n <= kMaxRootDegree) in
/// (lo, hi), increasing, into `roots` (returns their count); when `flat` is not null,
/// the critical points (the roots of p', where p is not exactly 0) and p there go into
/// `flat` and `flat_values` (count in `flat_count`), for the caller to judge which are
/// double roots within its coefficients' errors. Roots are found to `tolerance`
/// relative to max(1, |x|).
inline int real_roots(const double* c, int n, double lo, double hi, double* roots, double* flat, double* flat_values,
                      int* flat_count, double tolerance = 1e-14) {
    if (flat_count) *flat_count = 0;
    if (n <= 0) return 0;
    if (n == 1) {
        const double x = -c[0] / c[1];
        if (x > lo && x < hi) {
            roots[0] = x;
            return 1;
        }
        return 0;
    }
    if (n == 2 && !flat) {  // critical points of a cubic: the stable quadratic formula
        const double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
        if (disc < 0.0) return 0;
        const double q = -0.5 * (c[1] + std::copysign(std::sqrt(disc), c[1]));
        double x1 = q / c[2], x2 = q != 0.0 ? c[0] / q : x1;
        if (x1 > x2) std::swap(x1, x2);
        int count = 0;
        if (x1 > lo && x1 < hi) roots[count++] = x1;
        if (x2 > lo && x2 < hi && x2 != x1) roots[count++] = x2;
        return count;
    }
    double d[kMaxRootDegree];
    for (int k = 0; k < n; ++k) d[k] = (k + 1) * c[k + 1];
    double points[kMaxRootDegree + 1];
    points[0] = lo;
    // The critical points need less accuracy: p is flat there, so an error e in one
    // moves p(x) by p'' e^2 / 2 only.
    const int crit = real_roots(d, n - 1, lo, hi, points + 1, nullptr, nullptr, nullptr, 1e-9);
    points[crit + 1] = hi;
    double values[kMaxRootDegree + 1];
    for (int k = 0; k < crit + 2; ++k) values[k] = horner(c, n, points[k]);
    int count = 0;
    for (int k = 0; k + 1 < crit + 2; ++k) {
        const double va = values[k], vb = values[k + 1];
        if (va == 0.0 && k > 0) {
            roots[count++] = points[k];  // exactly on a critical point
        } else if ((va < 0.0 && vb > 0.0) || (va > 0.0 && vb < 0.0)) {
            double a = points[k], b = points[k + 1];
            // The outer pieces reach to the root bound: start nearer.
            if (k == 0 && crit > 0) a = outer_bracket(c, n, b, vb, a);
            else if (k == crit && crit > 0) b = outer_bracket(c, n, a, va, b);
            roots[count++] = bracketed_root(c, n, a, b, va < 0.0, tolerance);
        }
    }
    if (flat) {
        for (int k = 1; k <= crit; ++k) {
            if (values[k] != 0.0) {
                flat[*flat_count] = points[k];
                flat_values[(*flat_count)++] = values[k];
            }
        }
    }
    return count;
}

}  // namespace vam::detail
