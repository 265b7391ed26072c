// vam-elastostatics-figures: how far the platform gives along a straight motion in each
// actuating mode (docs/elastostatics.md, "Figures"). By default the stiff table-top
// example (examples/geometries/tabletop_stiff.json) on the straight motion of the
// demonstration query (vam::planner::demonstration_request(): (4.2, 0.25, 10 deg) to
// (7.65, 3.6, 10 deg)) under a 20 N force at P.
//
// At each of --samples poses evenly spaced on the motion, for each mode: the largest
// translation of P under a force of --force newtons in any direction of the plane
// (force times the largest singular value of C's translational 2x2 block), and, with
// --wrench, the translation under that wrench; whether the mode is valid by the
// planner's default thresholds (kappa_F^-1 > 0.15, psi < 75 deg). Prints one JSON
// object per line: "settings", one "sample" per pose, and a "summary": per mode the
// smallest and largest translation over the motion, and the same for the best mode at
// each pose (of all eight, and of the valid ones). Millimetres throughout; null where C
// is unbounded.

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "vam/elastostatics/compliance.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace {

using namespace vam;
using Json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

Pose parse_pose(const std::string& text, const std::string& field) {
    double x = 0, y = 0, phi = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &phi, &tail) != 3)
        throw_invalid(field, "must be X,Y,PHI_DEG, got \"" + text + "\"");
    return {x, y, deg_to_rad(phi)};
}

Json mm(double metres) { return std::isfinite(metres) ? Json(1e3 * metres) : Json(nullptr); }

// Smallest and largest of a series, as {"min_mm", "max_mm"}, and how many were unbounded.
struct Range {
    double lo = kInf, hi = 0.0;
    int unbounded = 0, count = 0;
    void add(double v) {
        ++count;
        if (!std::isfinite(v)) {
            ++unbounded;
            hi = kInf;
            return;
        }
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    Json json() const {
        return {{"min_mm", count > unbounded ? mm(lo) : Json(nullptr)}, {"max_mm", mm(hi)}, {"unbounded", unbounded},
                {"samples", count}};
    }
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Deflection of each actuating mode along a straight motion (docs/elastostatics.md)"};
    std::string geometry = VAM_SOURCE_DIR "/examples/geometries/tabletop_stiff.json";
    std::string start = "4.2,0.25,10", goal = "7.65,3.6,10", wrench_text;
    int samples = 101;
    double force = 20.0;
    app.add_option("--geometry", geometry, "geometry file with an elastostatics object");
    app.add_option("--start", start, "X,Y,PHI_DEG (default: the demonstration query's start)");
    app.add_option("--goal", goal, "X,Y,PHI_DEG (default: the demonstration query's goal)");
    app.add_option("--samples", samples, "poses on the motion, both ends included")->check(CLI::Range(2, 100000));
    app.add_option("--force", force, "force magnitude, N, in the worst direction")->check(CLI::PositiveNumber);
    app.add_option("--wrench", wrench_text, "FX,FY,MZ (N, N m): also report the translation under this wrench");
    CLI11_PARSE(app, argc, argv);
    try {
        const Mechanism mech(Geometry::load(geometry));
        if (!mech.geometry().elastostatics) throw_invalid(geometry, "has no elastostatics object");
        const ElastostaticModel model(mech);
        const ModeEvaluator evaluator(mech);
        const Pose a = parse_pose(start, "start"), b = parse_pose(goal, "goal");
        std::optional<Eigen::Vector3d> wrench;
        if (!wrench_text.empty()) {
            double fx = 0, fy = 0, mz = 0;
            char tail = 0;
            if (std::sscanf(wrench_text.c_str(), "%lf,%lf,%lf%c", &fx, &fy, &mz, &tail) != 3)
                throw_invalid("wrench", "must be FX,FY,MZ");
            wrench = Eigen::Vector3d(fx, fy, mz);
        }
        std::cout << Json{{"record", "settings"}, {"geometry", geometry}, {"start", start}, {"goal", goal},
                          {"samples", samples}, {"force_N", force},
                          {"wrench", wrench ? Json{(*wrench)[0], (*wrench)[1], (*wrench)[2]} : Json(nullptr)},
                          {"length_unit_m", model.length_unit()}}
                         .dump()
                  << "\n";
        ElastostaticData data;
        std::array<Range, 8> per_mode, per_mode_wrench;
        Range best, best_valid, best_wrench;
        for (int s = 0; s < samples; ++s) {
            const Pose pose = interpolate(a, b, double(s) / (samples - 1));
            const auto& c = compliances(model, data, pose);
            const ModeSet valid = evaluator.valid_modes(pose);
            Json worst = Json::array(), under = Json::array();
            double lowest = kInf, lowest_valid = kInf, lowest_wrench = kInf;
            int best_mode = 0;
            for (int n = 0; n < 8; ++n) {
                double t = kInf;
                if (c[n].bounded()) {
                    const Eigen::Matrix2d cpp = c[n].matrix.topLeftCorner<2, 2>();
                    t = force * Eigen::JacobiSVD<Eigen::Matrix2d>(cpp).singularValues()[0];
                }
                per_mode[n].add(t);
                worst.push_back(mm(t));
                if (t < lowest) {
                    lowest = t;
                    best_mode = n + 1;
                }
                if (valid.contains(ActuatingMode::from_number(n + 1))) lowest_valid = std::min(lowest_valid, t);
                if (wrench) {
                    const double tw = c[n].bounded() ? (c[n].matrix * *wrench).head<2>().norm() : kInf;
                    per_mode_wrench[n].add(tw);
                    under.push_back(mm(tw));
                    lowest_wrench = std::min(lowest_wrench, tw);
                }
            }
            best.add(lowest);
            best_valid.add(lowest_valid);
            if (wrench) best_wrench.add(lowest_wrench);
            Json rec{{"record", "sample"}, {"x", pose.x}, {"y", pose.y}, {"phi_deg", rad_to_deg(pose.phi)},
                     {"worst_direction_mm", worst}, {"best_mode", best_mode}, {"valid_modes", valid.str()}};
            if (wrench) rec["wrench_mm"] = under;
            std::cout << rec.dump() << "\n";
        }
        Json modes = Json::object();
        for (int n = 0; n < 8; ++n) {
            Json m = per_mode[n].json();
            if (wrench) m["wrench"] = per_mode_wrench[n].json();
            modes[std::to_string(n + 1)] = m;
        }
        Json summary{{"record", "summary"}, {"modes", modes}, {"best_mode", best.json()},
                     {"best_valid_mode", best_valid.json()}};
        if (wrench) summary["best_mode_wrench"] = best_wrench.json();
        std::cout << summary.dump() << "\n";
    } catch (const Error& e) {
        std::cerr << "vam-elastostatics-figures: " << e.what() << "\n";
        return e.kind() == Error::Kind::InvalidInput ? 3 : 1;
    }
    return 0;
}
