#pragma once
// Boost.Geometry types of the collision layer (private: the public headers speak Vec2).

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>
#include <boost/geometry/index/rtree.hpp>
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
