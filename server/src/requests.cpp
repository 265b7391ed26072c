#include "requests.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "vam/base/error.hpp"
#include "vam/base/json_document.hpp"
#include "vam/validity/workspace.hpp"
#include "vam/requests/options.hpp"
#include "vam/requests/values.hpp"

namespace vam::server {
namespace {

using nlohmann::json;

/// The body as a JSON object whose keys are all among `allowed`.
json read_object(const std::string& body, std::initializer_list<const char*> allowed) {
    const json doc = parse_json_object(body, "request body");
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        bool known = false;
        for (const char* k : allowed) known = known || it.key() == k;
        if (!known) throw_invalid(it.key(), "unknown key");
    }
    return doc;
}

double finite_number(const json& v, const std::string& key) {
    if (!v.is_number()) throw_invalid(key, "must be a number, got " + std::string(v.type_name()));
    const double d = v.get<double>();
    require_finite(key, d);
    return d;
}

/// A whole number in [lo, hi] (a JSON integer, or a float with no fraction).
long long whole_number(const json& v, const std::string& key, long long lo, long long hi) {
    const double d = finite_number(v, key);
    if (d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi)) {
        throw_invalid(key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                               v.dump());
    }
    return v.is_number_integer() ? v.get<long long>() : static_cast<long long>(d);
}

/// [x, y, phi_deg] as a pose with phi in radians.
Pose pose_of(const json& v, const std::string& key) {
    if (!v.is_array() || v.size() != 3) throw_invalid(key, "must be [x, y, phi_deg], three numbers");
    return Pose{finite_number(v[0], key + "[0]"), finite_number(v[1], key + "[1]"),
                deg_to_rad(finite_number(v[2], key + "[2]"))};
}

/// A query parameter as a finite decimal number (as the CLI reads numbers).
double query_number(const std::string& key, const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    const bool decimal = text.find_first_not_of("0123456789+-.eE") == std::string::npos;
    if (text.empty() || !decimal || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        throw_invalid(key, "must be a finite number, got \"" + text + "\"");
    }
    return v;
}

/// The map's orientation in degrees, within the bound of the program's --phi (the
/// option table's): a larger one would lose its digits, and the map would say null.
double map_phi(double phi_deg, const std::string& text) {
    requests::check_bounds(requests::option("workspace", "phi_deg"), phi_deg, text, "phi_deg");
    return deg_to_rad(phi_deg);
}

/// The "scene" key of a body: a scene file's object (docs/conventions.md section 7).
std::shared_ptr<const Scene> scene_of(const json& doc) {
    if (!doc.contains("scene")) return nullptr;
    if (!doc["scene"].is_object()) throw_invalid("scene", "must be a scene object");
    return std::make_shared<const Scene>(Scene::from_json(doc["scene"].dump(), "scene"));
}

/// A grid size: a whole number from `text`, at most the server's cap (the lower bound is PositionGrid's).
int grid_of(double g, const std::string& text, const ServerSettings& settings) {
    if (g != std::floor(g)) throw_invalid("grid", "must be a whole number, got " + text);
    if (g < PositionGrid::kMinGridSize) {  // before the conversion: -1e300 is no int
        throw_invalid("grid", "must be at least " + std::to_string(PositionGrid::kMinGridSize) + ", got " + text);
    }
    if (g > settings.max_grid) {
        throw_invalid("grid", "must be at most " + std::to_string(settings.max_grid) + " (the server's cap), got " + text);
    }
    return static_cast<int>(g);
}

}  // namespace

IndicesRequest parse_indices_request(const std::string& body, const ServerSettings& settings) {
    const json doc = read_object(body, {"poses", "mode", "scene", "process_wrench"});
    IndicesRequest r;
    r.scene = scene_of(doc);
    if (doc.contains("process_wrench")) {
        const json& w = doc["process_wrench"];
        if (!w.is_array() || w.size() != 3) throw_invalid("process_wrench", "must be [Fx, Fy, Mz], three numbers");
        Eigen::Vector3d wrench;
        for (int i = 0; i < 3; ++i) {
            const std::string key = "process_wrench[" + std::to_string(i) + "]";
            wrench[i] = finite_number(w[static_cast<std::size_t>(i)], key);
            // The bound of `vam indices --process-wrench` (the option table's).
            requests::check_bounds(requests::option("indices", "process_wrench"), wrench[i],
                                   w[static_cast<std::size_t>(i)].dump(), key);
        }
        r.process_wrench = wrench;
    }
    if (doc.contains("mode")) r.mode = static_cast<int>(whole_number(doc["mode"], "mode", 0, 8));
    if (!doc.contains("poses")) throw_invalid("poses", "is required: [[x, y, phi_deg], ...]");
    const json& poses = doc["poses"];
    if (!poses.is_array()) throw_invalid("poses", "must be an array of [x, y, phi_deg]");
    if (poses.size() > settings.max_poses) {
        throw_invalid("poses", "at most " + std::to_string(settings.max_poses) + " poses per request, got " +
                                   std::to_string(poses.size()));
    }
    r.poses.reserve(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) r.poses.push_back(pose_of(poses[i], "poses[" + std::to_string(i) + "]"));
    return r;
}

MapRequest parse_map_request(const std::multimap<std::string, std::string>& query, const ServerSettings& settings) {
    MapRequest r;
    for (const auto& [key, value] : query) {
        if (query.count(key) > 1) throw_invalid(key, "given more than once");
        if (key == "phi_deg") {
            r.phi = map_phi(query_number(key, value), value);
        } else if (key == "grid") {
            r.grid = grid_of(query_number(key, value), "\"" + value + "\"", settings);
        } else {
            throw_invalid(key, "unknown query parameter");
        }
    }
    return r;
}

MapRequest parse_map_body(const std::string& body, const ServerSettings& settings) {
    const json doc = read_object(body, {"phi_deg", "grid", "scene"});
    MapRequest r;
    if (doc.contains("phi_deg")) r.phi = map_phi(finite_number(doc["phi_deg"], "phi_deg"), doc["phi_deg"].dump());
    if (doc.contains("grid")) r.grid = grid_of(finite_number(doc["grid"], "grid"), doc["grid"].dump(), settings);
    r.scene = scene_of(doc);
    return r;
}

}  // namespace vam::server
