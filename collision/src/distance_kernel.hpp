#pragma once
// Distances between the bodies' cores (segments, a triangle) and filled obstacles, on
// the hot path of every feasibility check. Boost.Geometry computes the same numbers
// (tests/validity/test_feasibility.cpp compares them on random cases) but spends
// ~0.4 us on one segment-polygon distance, where these few orientation tests and
// point-segment distances take a few tens of ns (microbenchmark in BENCHMARKS.md).

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "vam/kinematics/geometry.hpp"

namespace vam::detail {

inline double point_segment_sq(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a, w = p - a;
    const double len_sq = d.squaredNorm();
    const double t = len_sq > 0.0 ? std::clamp(w.dot(d) / len_sq, 0.0, 1.0) : 0.0;
    return (w - t * d).squaredNorm();
}

// Whether the closed segments ab and cd share a point (touching and collinear overlap included).
inline bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    // Touching or collinear cases: an endpoint on the other segment.
    return (d1 == 0 && point_segment_sq(c, a, b) == 0) || (d2 == 0 && point_segment_sq(d, a, b) == 0) ||
           (d3 == 0 && point_segment_sq(a, c, d) == 0) || (d4 == 0 && point_segment_sq(b, c, d) == 0);
}

inline double segment_segment(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    if (segments_intersect(a, b, c, d)) return 0.0;
    return std::sqrt(std::min({point_segment_sq(a, c, d), point_segment_sq(b, c, d), point_segment_sq(c, a, b),
                               point_segment_sq(d, a, b)}));
}

// Crossing-number test; points on the boundary may go either way (their distance is 0).
inline bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& v) {
    bool inside = false;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
        if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
            p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x())
            inside = !inside;
    }
    return inside;
}

inline bool point_in_triangle(const Vec2& p, const std::array<Vec2, 3>& t) {
    const double d0 = cross(t[1] - t[0], p - t[0]), d1 = cross(t[2] - t[1], p - t[1]), d2 = cross(t[0] - t[2], p - t[2]);
    return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
}

/// Segment ab to the filled polygon: 0 when they meet or ab lies inside.
inline double segment_polygon(const Vec2& a, const Vec2& b, const std::vector<Vec2>& poly) {
    if (point_in_polygon(a, poly)) return 0.0;
    double best = INFINITY;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        best = std::min(best, segment_segment(a, b, poly[j], poly[i]));
        if (best == 0.0) break;
    }
    return best;
}

/// The filled triangle to the filled polygon.
inline double triangle_polygon(const std::array<Vec2, 3>& t, const std::vector<Vec2>& poly) {
    if (point_in_triangle(poly.front(), t)) return 0.0;
    double best = INFINITY;
    for (int k = 0; k < 3 && best > 0.0; ++k) best = std::min(best, segment_polygon(t[k], t[(k + 1) % 3], poly));
    return best;
}

/// The filled triangle to a point.
inline double triangle_point(const std::array<Vec2, 3>& t, const Vec2& p) {
    if (point_in_triangle(p, t)) return 0.0;
    return std::sqrt(std::min({point_segment_sq(p, t[0], t[1]), point_segment_sq(p, t[1], t[2]),
                               point_segment_sq(p, t[2], t[0])}));
}

/// The filled triangle to segment ab.
inline double triangle_segment(const std::array<Vec2, 3>& t, const Vec2& a, const Vec2& b) {
    if (point_in_triangle(a, t)) return 0.0;
    return std::min({segment_segment(a, b, t[0], t[1]), segment_segment(a, b, t[1], t[2]),
                     segment_segment(a, b, t[2], t[0])});
}

}  // namespace vam::detail
