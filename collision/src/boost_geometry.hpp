#pragma once
// Boost.Geometry types of the collision layer (private: the public headers speak Vec2).

// GCC 12 reports -Wmaybe-uninitialized inside Boost.Geometry's rescale policy, a false
// positive in the library's header; the warning is off for these headers' lines only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>
#include <boost/geometry/index/rtree.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <boost/iterator/function_output_iterator.hpp>

#include <vector>

#include "vam/kinematics/geometry.hpp"

namespace vam::detail {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgSegment = bg::model::segment<BgPoint>;
using BgBox = bg::model::box<BgPoint>;
/// Counter-clockwise, closed.
using BgPolygon = bg::model::polygon<BgPoint, false, true>;

inline BgPoint to_bg(const Vec2& v) { return BgPoint(v.x(), v.y()); }

/// A polygon from vertices (not closed), corrected to Boost's orientation and closure.
inline BgPolygon make_polygon(const std::vector<Vec2>& vertices) {
    BgPolygon p;
    for (const Vec2& v : vertices) p.outer().push_back(to_bg(v));
    bg::correct(p);
    return p;
}

}  // namespace vam::detail
