#include "vam/collision/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>

#include <nlohmann/json.hpp>

#include "boost_geometry.hpp"
#include "vam/base/error.hpp"
#include "vam/base/input_file.hpp"
#include "vam/base/json_document.hpp"
#include "vam/base/number_text.hpp"

namespace vam {
namespace {

using nlohmann::json;

std::string obstacle_field(const std::string& source, std::size_t index) {
    return source + " obstacle " + std::to_string(index + 1);
}

Vec2 read_point(const json& j, const std::string& field) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
        throw_invalid(field, "must be a pair of numbers [x, y]");
    return Vec2(j[0].get<double>(), j[1].get<double>());
}

double read_number(const json& j, const std::string& field) {
    if (!j.is_number()) throw_invalid(field, "must be a number");
    return j.get<double>();
}

int read_layer(const json& j, const std::string& field) {
    if (!j.is_number_integer()) throw_invalid(field, "must be an integer layer");
    // Range-checked before the conversion: 4294967298 must not read as layer 2.
    const bool in_range = j.is_number_unsigned() ? j.get<std::uint64_t>() <= static_cast<std::uint64_t>(Scene::kMaxLayer)
                                                 : j.get<std::int64_t>() >= -Scene::kMaxLayer && j.get<std::int64_t>() <= Scene::kMaxLayer;
    if (!in_range) {
        throw_invalid(field, "layer " + j.dump() + " is outside [-" + std::to_string(Scene::kMaxLayer) + ", " +
                                 std::to_string(Scene::kMaxLayer) + "]");
    }
    return j.get<int>();
}

Obstacle read_obstacle(const json& j, const std::string& field) {
    if (!j.is_object()) throw_invalid(field, "must be an object {\"polygon\": [...]} or {\"circle\": {...}}");
    Obstacle o;
    int shapes = 0;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        if (key == "polygon") {
            ++shapes;
            o.shape = Obstacle::Shape::Polygon;
            if (!it->is_array()) throw_invalid(field, "polygon must be an array of [x, y] vertices");
            for (std::size_t k = 0; k < it->size(); ++k)
                o.polygon.push_back(read_point((*it)[k], field + " vertex " + std::to_string(k + 1)));
            // A closing vertex equal to the first is allowed and dropped.
            if (o.polygon.size() > 1 && o.polygon.front() == o.polygon.back()) o.polygon.pop_back();
        } else if (key == "circle") {
            ++shapes;
            o.shape = Obstacle::Shape::Circle;
            if (!it->is_object()) throw_invalid(field, "circle must be {\"center\": [x, y], \"radius\": r}");
            bool have_center = false, have_radius = false;
            for (auto c = it->begin(); c != it->end(); ++c) {
                if (c.key() == "center") o.center = read_point(*c, field + " center"), have_center = true;
                else if (c.key() == "radius") o.radius = read_number(*c, field + " radius"), have_radius = true;
                else throw_invalid(field, "circle: unknown key \"" + c.key() + "\" (expected center, radius)");
            }
            if (!have_center || !have_radius) throw_invalid(field, "circle needs both center and radius");
        } else if (key == "layers") {
            if (!it->is_array()) throw_invalid(field + " layers", "must be an array of integers");
            std::vector<int> layers;
            for (const auto& l : *it) layers.push_back(read_layer(l, field + " layers"));
            o.layers = layers;
        } else {
            throw_invalid(field, "unknown key \"" + key + "\" (expected polygon or circle, and layers)");
        }
    }
    if (shapes != 1) throw_invalid(field, "must have exactly one of polygon and circle");
    return o;
}

// Scenes are in the mechanism's length units; beyond this, Boost.Geometry's robust
// predicates overflow (its rescaling to integers) and nothing useful is near anyway.
constexpr double kMaxCoordinate = 1e6;

void require_coordinate(const std::string& field, double v) {
    require_finite(field, v);
    if (!(std::abs(v) <= kMaxCoordinate)) throw_invalid(field, "must lie within +-1e6, got " + number_text(v));
}

void validate_obstacle(const Obstacle& o, const std::string& field) {
    if (o.shape == Obstacle::Shape::Circle) {
        require_coordinate(field + " center", o.center.x());
        require_coordinate(field + " center", o.center.y());
        require_coordinate(field + " radius", o.radius);
        if (!(o.radius > 0.0)) throw_invalid(field, "circle radius must be positive, got " + number_text(o.radius));
        return;
    }
    if (o.polygon.size() < 3)
        throw_invalid(field, "polygon has " + std::to_string(o.polygon.size()) + " vertices; it needs at least 3");
    for (std::size_t k = 0; k < o.polygon.size(); ++k) {
        require_coordinate(field + " vertex " + std::to_string(k + 1), o.polygon[k].x());
        require_coordinate(field + " vertex " + std::to_string(k + 1), o.polygon[k].y());
    }
    const detail::BgPolygon p = detail::make_polygon(o.polygon);
    bool self_intersecting = false, valid = false;
    std::string message;
    try {
        detail::bg::validity_failure_type failure = detail::bg::no_failure;
        detail::bg::is_valid(p, failure);
        self_intersecting = failure == detail::bg::failure_self_intersections || detail::bg::intersects(p);
        valid = detail::bg::is_valid(p, message);
    } catch (const std::exception& e) {  // Boost.Geometry's numeric conversions
        throw_invalid(field, std::string("polygon cannot be checked: ") + e.what());
    }
    if (self_intersecting) throw_invalid(field, "polygon is self-intersecting");
    if (!(std::abs(detail::bg::area(p)) > 0.0)) throw_invalid(field, "polygon has zero area");
    if (!valid) throw_invalid(field, "polygon is not simple: " + message);
}

}  // namespace

bool Obstacle::on_layer(int layer) const {
    return !layers || std::find(layers->begin(), layers->end(), layer) != layers->end();
}

void Scene::validate(const std::string& source) const {
    // Every pose check visits every edge: the vertex count bounds the work of one check,
    // so that the planners' budgets hold whatever the scene (docs/conventions.md section 7).
    std::size_t vertices = 0;
    for (const Obstacle& o : obstacles) vertices += o.shape == Obstacle::Shape::Polygon ? o.polygon.size() : 1;
    if (vertices > kMaxVertices) {
        throw_invalid(source + ".obstacles", "has " + std::to_string(vertices) + " polygon vertices, above the bound of " +
                                                 std::to_string(kMaxVertices) +
                                                 " (each pose check visits every edge); simplify the polygons");
    }
    for (std::size_t i = 0; i < obstacles.size(); ++i) validate_obstacle(obstacles[i], obstacle_field(source, i));
    const std::pair<const char*, double> radii[] = {
        {"link_radius", link_radius}, {"platform_radius", platform_radius}, {"clearance", clearance}};
    for (const auto& r : radii) {
        require_coordinate(source + "." + r.first, r.second);
        if (r.second < 0.0) throw_invalid(source + "." + r.first, "must not be negative, got " + number_text(r.second));
    }
}

Scene Scene::from_json(const std::string& text, const std::string& source) {
    const json j = parse_json_object(text, source);
    Scene s;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const std::string field = source + "." + key;
        if (key == "obstacles") {
            if (!it->is_array()) throw_invalid(field, "must be an array of obstacles");
            for (std::size_t k = 0; k < it->size(); ++k) s.obstacles.push_back(read_obstacle((*it)[k], obstacle_field(source, k)));
        } else if (key == "link_radius") {
            s.link_radius = read_number(*it, field);
        } else if (key == "platform_radius") {
            s.platform_radius = read_number(*it, field);
        } else if (key == "clearance") {
            s.clearance = read_number(*it, field);
        } else if (key == "self_interference") {
            if (!it->is_boolean()) throw_invalid(field, "must be true or false");
            s.self_interference = it->get<bool>();
        } else if (key == "layers") {
            if (!it->is_object()) throw_invalid(field, "must be an object {\"proximal\": n, \"distal\": n, \"platform\": n}");
            for (auto l = it->begin(); l != it->end(); ++l) {
                const std::string lf = field + "." + l.key();
                if (l.key() == "proximal") s.layers.proximal = read_layer(*l, lf);
                else if (l.key() == "distal") s.layers.distal = read_layer(*l, lf);
                else if (l.key() == "platform") s.layers.platform = read_layer(*l, lf);
                else throw_invalid(lf, "unknown body (expected proximal, distal, platform)");
            }
        } else {
            throw_invalid(field, "unknown key (expected obstacles, link_radius, platform_radius, clearance, layers, "
                                 "self_interference)");
        }
    }
    s.validate(source);
    for (Obstacle& o : s.obstacles) {
        if (o.shape != Obstacle::Shape::Polygon) continue;
        // Counter-clockwise from here on, whatever the file's orientation.
        double area2 = 0.0;
        for (std::size_t k = 0; k < o.polygon.size(); ++k) {
            const Vec2& p = o.polygon[k];
            const Vec2& q = o.polygon[(k + 1) % o.polygon.size()];
            area2 += p.x() * q.y() - p.y() * q.x();
        }
        if (area2 < 0.0) std::reverse(o.polygon.begin(), o.polygon.end());
    }
    return s;
}

Scene Scene::load(const std::string& path) { return from_json(read_input_file(path, kMaxJsonBytes), path); }

std::string Scene::to_json() const {
    json j;
    json obs = json::array();
    for (const Obstacle& o : obstacles) {
        json e;
        if (o.shape == Obstacle::Shape::Polygon) {
            json poly = json::array();
            for (const Vec2& v : o.polygon) poly.push_back({v.x(), v.y()});
            e["polygon"] = poly;
        } else {
            e["circle"] = {{"center", {o.center.x(), o.center.y()}}, {"radius", o.radius}};
        }
        if (o.layers) e["layers"] = *o.layers;
        obs.push_back(e);
    }
    j["obstacles"] = obs;
    j["link_radius"] = link_radius;
    j["platform_radius"] = platform_radius;
    j["clearance"] = clearance;
    j["layers"] = {{"proximal", layers.proximal}, {"distal", layers.distal}, {"platform", layers.platform}};
    j["self_interference"] = self_interference;
    return j.dump(2);
}

}  // namespace vam
