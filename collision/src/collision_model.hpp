#pragma once
// The immutable collision model behind vam::Feasibility and its distance queries.

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "boost_geometry.hpp"
#include "vam/collision/feasibility.hpp"

namespace vam {

namespace bgi = boost::geometry::index;

/// An axis-aligned box.
struct Box {
    double lo_x, lo_y, hi_x, hi_y;
};

struct Feasibility::Model {
    Mechanism mechanism;
    std::shared_ptr<const Scene> scene;  // null: joint limits only
    bool limited = false;                // the geometry has joint limits
    std::vector<Box> boxes;                             // per obstacle
    std::array<std::vector<int>, 3> obstacles_of_kind;  // obstacles on each body kind's layer
    using Entry = std::pair<detail::BgBox, int>;
    std::unique_ptr<bgi::rtree<Entry, bgi::quadratic<16>>> rtree;  // when there are many obstacles
    std::vector<std::pair<Body, Body>> self_pairs;  // same layer, no shared joint
    double max_platform_radius = 0.0;               // max |c_i|: the platform's reach about P

    Model(const Mechanism& m, std::shared_ptr<const Scene> s);
    double radius(Body::Kind kind) const;
    int layer(Body::Kind kind) const;
};

namespace detail {

/// More obstacles than this go into an R-tree.
constexpr std::size_t kRtreeThreshold = 16;

/// The nearest body-obstacle and body-body pairs at a posture. Obstacles farther
/// than `horizon` from a body may be left out (reported distances are then capped at
/// `horizon`), so that an R-tree query stays local.
void nearest_pairs(const Feasibility::Model& model, const Posture& q, double horizon, Proximity& obstacle,
                   Proximity& self);

}  // namespace detail
}  // namespace vam
