#include "vam/kinematics/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "actuator_limits_json.hpp"
#include "dynamics_json.hpp"
#include "elastostatics_json.hpp"
#include "vam/base/error.hpp"
#include "vam/base/input_file.hpp"
#include "vam/base/json_document.hpp"

namespace vam {
namespace {

using detail::cross;

constexpr double kFoldTolerance = 1e-9;

std::string format_number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

void validate_triangle(const std::array<Vec2, 3>& pts, const std::string& field) {
    double scale = 0.0;
    for (int i = 0; i < 3; ++i) {
        require_finite(field + "[" + std::to_string(i) + "][0]", pts[i].x());
        require_finite(field + "[" + std::to_string(i) + "][1]", pts[i].y());
        scale = std::max(scale, (pts[i] - pts[(i + 1) % 3]).norm());
    }
    const double area2 = std::abs(cross(pts[1] - pts[0], pts[2] - pts[0]));
    if (!(scale > 0.0) || area2 <= 1e-9 * scale * scale) {
        throw_invalid(field, "the three points are collinear or coincide (degenerate triangle)");
    }
    if (scale < 1e-9) {
        throw_invalid(field, "the triangle is smaller than 1e-9 (the accepted range of lengths is [1e-9, 1e9])");
    }
}

}  // namespace

std::string to_string(DriveModel drive) { return drive == DriveModel::Relative ? "relative" : "parallelogram"; }

DriveModel parse_drive_model(const std::string& text) {
    if (text == "relative") return DriveModel::Relative;
    if (text == "parallelogram") return DriveModel::Parallelogram;
    throw_invalid("drive", "must be \"relative\" or \"parallelogram\", got \"" + text + "\"");
}

Geometry::Geometry() {
    const double s3 = std::sqrt(3.0);
    base_points = {Vec2(0.0, 0.0), Vec2(10.0, 0.0), Vec2(5.0, 5.0 * s3)};
    platform_points = {Vec2(-2.5, -5.0 / (2.0 * s3)), Vec2(2.5, -5.0 / (2.0 * s3)), Vec2(0.0, 5.0 / s3)};
}

void Geometry::validate() const {
    validate_triangle(base_points, "base_points");
    validate_triangle(platform_points, "platform_points");
    // The accepted range of lengths (docs/conventions.md section 1): the indices' division-
    // free products reach the 20th power of a length (kappa.hpp), which overflows a double
    // beyond about 1e15 (a geometry scaled by 1e14 gave kappa_F^-1 = 1 with valid = 0).
    // Within [1e-9, 1e9] every index is the same under a uniform scaling.
    constexpr double kMinLength = 1e-9, kMaxLength = 1e9;
    const auto in_range = [&](const std::string& field, double v) {
        if (std::fabs(v) > kMaxLength) throw_invalid(field, "must lie within +-1e9 (the accepted range of lengths), got " + format_number(v));
    };
    for (int i = 0; i < 3; ++i) {
        const std::string idx = "[" + std::to_string(i) + "]";
        for (int c = 0; c < 2; ++c) {
            in_range("base_points" + idx, base_points[i][c]);
            in_range("platform_points" + idx, platform_points[i][c]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        const std::string idx = "[" + std::to_string(i) + "]";
        require_finite("proximal_lengths" + idx, proximal_lengths[i]);
        require_finite("distal_lengths" + idx, distal_lengths[i]);
        if (!(proximal_lengths[i] > 0.0)) throw_invalid("proximal_lengths" + idx, "must be positive");
        if (!(distal_lengths[i] > 0.0)) throw_invalid("distal_lengths" + idx, "must be positive");
        for (const auto& [name, v] : {std::pair<const char*, double>{"proximal_lengths", proximal_lengths[i]},
                                      std::pair<const char*, double>{"distal_lengths", distal_lengths[i]}}) {
            if (v < kMinLength || v > kMaxLength) {
                throw_invalid(name + idx, "must lie in [1e-9, 1e9] (the accepted range of lengths), got " + format_number(v));
            }
        }
        if (platform_points[i].norm() == 0.0) {
            throw_invalid("platform_points" + idx, "coincides with the operation point P");
        }
    }
    joint_limits.validate();
    if (dynamics) dynamics->validate(drive);
    actuator_limits.validate();
    if (elastostatics) elastostatics->validate();
}

namespace {

std::array<Vec2, 3> read_points(const nlohmann::json& j, const std::string& field) {
    if (!j.is_array() || j.size() != 3) throw_invalid(field, "must be an array of three [x, y] points");
    std::array<Vec2, 3> pts;
    for (int i = 0; i < 3; ++i) {
        const auto& p = j[i];
        const std::string f = field + "[" + std::to_string(i) + "]";
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
            throw_invalid(f, "must be a pair of numbers [x, y]");
        }
        pts[i] = Vec2(p[0].get<double>(), p[1].get<double>());
    }
    return pts;
}

std::array<double, 3> read_lengths(const nlohmann::json& j, const std::string& field) {
    if (!j.is_array() || j.size() != 3) throw_invalid(field, "must be an array of three numbers");
    std::array<double, 3> v{};
    for (int i = 0; i < 3; ++i) {
        if (!j[i].is_number()) throw_invalid(field + "[" + std::to_string(i) + "]", "must be a number");
        v[i] = j[i].get<double>();
    }
    return v;
}

std::string read_string(const nlohmann::json& j, const std::string& field) {
    if (!j.is_string()) throw_invalid(field, "must be a string");
    return j.get<std::string>();
}

bool is_pair(const nlohmann::json& j) {
    return j.is_array() && j.size() == 2 && j[0].is_number() && j[1].is_number();
}

// docs/conventions.md section 7: one [lo, hi] for every leg, or three (null = that leg unlimited).
std::array<std::optional<AngleInterval>, 3> read_leg_limits(const nlohmann::json& j, const std::string& field) {
    std::array<std::optional<AngleInterval>, 3> out;
    if (is_pair(j)) {
        out.fill(AngleInterval{j[0].get<double>(), j[1].get<double>()});
        return out;
    }
    if (!j.is_array() || j.size() != 3)
        throw_invalid(field, "must be one [lo, hi] pair in degrees for every leg, or three (null for an unlimited leg)");
    for (int i = 0; i < 3; ++i) {
        if (j[i].is_null()) continue;
        if (!is_pair(j[i])) throw_invalid(field + "[" + std::to_string(i) + "]", "must be a pair of numbers [lo, hi] or null");
        out[i] = AngleInterval{j[i][0].get<double>(), j[i][1].get<double>()};
    }
    return out;
}

JointLimits read_joint_limits(const nlohmann::json& j, const std::string& field) {
    if (!j.is_object()) throw_invalid(field, "must be an object with keys alpha, elbow, absolute_distal, platform");
    JointLimits limits;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string f = field + "." + it.key();
        if (it.key() == "alpha") limits.alpha = read_leg_limits(*it, f);
        else if (it.key() == "elbow") limits.elbow = read_leg_limits(*it, f);
        else if (it.key() == "absolute_distal") limits.absolute_distal = read_leg_limits(*it, f);
        else if (it.key() == "platform") limits.platform = read_leg_limits(*it, f);
        else throw_invalid(f, "unknown joint (expected alpha, elbow, absolute_distal, platform)");
    }
    return limits;
}

nlohmann::json leg_limits_json(const std::array<std::optional<AngleInterval>, 3>& legs) {
    auto pair = [](const std::optional<AngleInterval>& l) {
        return l ? nlohmann::json::array({l->lo_deg, l->hi_deg}) : nlohmann::json(nullptr);
    };
    const bool same = legs[0] && legs[1] && legs[2] && legs[0]->lo_deg == legs[1]->lo_deg &&
                      legs[0]->lo_deg == legs[2]->lo_deg && legs[0]->hi_deg == legs[1]->hi_deg &&
                      legs[0]->hi_deg == legs[2]->hi_deg;
    if (same) return pair(legs[0]);
    return nlohmann::json::array({pair(legs[0]), pair(legs[1]), pair(legs[2])});
}

// Runs a parser whose errors name a bare field, and names `field` instead.
template <class F>
auto with_field(const std::string& field, F&& parse) {
    try {
        return parse();
    } catch (const Error& e) {
        throw Error(e.kind(), field, e.reason());
    }
}

}  // namespace

Geometry Geometry::from_json(const std::string& text, const std::string& source) {
    const nlohmann::json j = parse_json_object(text, source);
    Geometry g;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const std::string field = source + "." + key;
        if (key == "base_points") g.base_points = read_points(*it, field);
        else if (key == "platform_points") g.platform_points = read_points(*it, field);
        else if (key == "proximal_lengths") g.proximal_lengths = read_lengths(*it, field);
        else if (key == "distal_lengths") g.distal_lengths = read_lengths(*it, field);
        else if (key == "working_mode") g.working_mode = with_field(field, [&] { return WorkingMode::parse(read_string(*it, field)); });
        else if (key == "drive") g.drive = with_field(field, [&] { return parse_drive_model(read_string(*it, field)); });
        else if (key == "joint_limits") g.joint_limits = read_joint_limits(*it, field);
        else if (key == "dynamics") g.dynamics = detail::read_dynamics(*it, field);
        else if (key == "elastostatics") g.elastostatics = detail::read_elastostatics(*it, field);
        else if (key == "actuator_limits") g.actuator_limits = detail::read_actuator_limits(*it, field);
        else throw_invalid(field, "unknown key (expected base_points, platform_points, proximal_lengths, "
                                  "distal_lengths, working_mode, drive, joint_limits, dynamics, elastostatics, "
                                  "actuator_limits)");
    }
    try {
        g.validate();
    } catch (const Error& e) {
        throw_invalid(source + "." + e.field(), e.reason());
    }
    return g;
}

Geometry Geometry::load(const std::string& path) { return from_json(read_input_file(path, kMaxJsonBytes), path); }

std::string Geometry::to_json() const {
    nlohmann::json j;
    auto pts = [](const std::array<Vec2, 3>& p) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& v : p) a.push_back({v.x(), v.y()});
        return a;
    };
    j["base_points"] = pts(base_points);
    j["platform_points"] = pts(platform_points);
    j["proximal_lengths"] = proximal_lengths;
    j["distal_lengths"] = distal_lengths;
    j["working_mode"] = working_mode.str();
    j["drive"] = to_string(drive);
    if (!joint_limits.empty()) {
        nlohmann::json limits = nlohmann::json::object();
        auto put = [&](const char* name, const std::array<std::optional<AngleInterval>, 3>& legs) {
            if (legs[0] || legs[1] || legs[2]) limits[name] = leg_limits_json(legs);
        };
        put("alpha", joint_limits.alpha);
        put("elbow", joint_limits.elbow);
        put("absolute_distal", joint_limits.absolute_distal);
        put("platform", joint_limits.platform);
        j["joint_limits"] = limits;
    }
    if (dynamics) j["dynamics"] = detail::dynamics_json(*dynamics);
    if (elastostatics) j["elastostatics"] = detail::elastostatics_json(*elastostatics);
    if (!actuator_limits.empty()) j["actuator_limits"] = detail::actuator_limits_json(actuator_limits);
    return j.dump(2);
}

Mechanism::Mechanism() : Mechanism(Geometry{}) {}

Mechanism::Mechanism(const Geometry& geometry) : geometry_(geometry) {
    geometry_.validate();
    rho_ = 0.0;
    for (int i = 0; i < 3; ++i) {
        rho_ += geometry_.platform_points[i].norm() / 3.0;
        // A leg folded onto itself (|A_iC_i| at most 1e-9 of l1 + l2) is unreachable: there
        // the elbow's direction, hence every index, is 0/0 and depended on the direction
        // of approach (docs/conventions.md section 2).
        reach_min_[i] = std::max(std::abs(geometry_.proximal_lengths[i] - geometry_.distal_lengths[i]),
                                 kFoldTolerance * (geometry_.proximal_lengths[i] + geometry_.distal_lengths[i]));
        reach_max_[i] = geometry_.proximal_lengths[i] + geometry_.distal_lengths[i];
    }
}

Box2 Mechanism::reachable_box(double phi) const {
    // P = A_i + r u - R(phi) c_i with |r| <= reach_max: P lies in the disc of radius
    // reach_max about A_i - R(phi) c_i, for every leg; the box bounds the intersection.
    const double c = std::cos(phi), s = std::sin(phi);
    Box2 box{Vec2(-1e300, -1e300), Vec2(1e300, 1e300)};
    for (int i = 0; i < 3; ++i) {
        const Vec2& ci = geometry_.platform_points[i];
        const Vec2 centre = geometry_.base_points[i] - Vec2(c * ci.x() - s * ci.y(), s * ci.x() + c * ci.y());
        box.lo = box.lo.cwiseMax(Vec2(centre.array() - reach_max_[i]));
        box.hi = box.hi.cwiseMin(Vec2(centre.array() + reach_max_[i]));
    }
    return box;
}

Box2 Mechanism::reachable_box() const {
    // Over all phi, A_i - R(phi) c_i sweeps the circle of radius |c_i| about A_i.
    Box2 box{Vec2(-1e300, -1e300), Vec2(1e300, 1e300)};
    for (int i = 0; i < 3; ++i) {
        const double r = reach_max_[i] + geometry_.platform_points[i].norm();
        box.lo = box.lo.cwiseMax(Vec2(geometry_.base_points[i].array() - r));
        box.hi = box.hi.cwiseMin(Vec2(geometry_.base_points[i].array() + r));
    }
    return box;
}

}  // namespace vam
