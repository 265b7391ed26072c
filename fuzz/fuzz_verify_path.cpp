// Plan re-validation (vam::verify_path, docs/conventions.md section 5) on arbitrary paths: it
// throws vam::Error(InvalidInput) for what it refuses, and otherwise returns a verdict
// that agrees with the evaluator at the waypoints it must have checked.
//
// Motions are short (a total length of at most kMaxLength in the path metric): the
// re-check samples every motion at a fixed step, so its time grows with the length and
// a longer path only makes the fuzzer slower, not the search wider. Motions longer than
// kHuge are let through too: their sample count no longer fits an int, and the
// re-check must still fail them (an end far outside the workspace is unreachable).

#include <cmath>

#include "fuzz_support.hpp"
#include "vam/base/error.hpp"
#include "vam/path/verify.hpp"

namespace {
constexpr double kMaxLength = 20.0;
constexpr double kHuge = 1e8;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const vam::Mechanism mechanism;
    static const vam::ModeEvaluator evaluator(mechanism);
    const double rho = mechanism.characteristic_length();
    vam::fuzz::ByteReader in(data, size);

    const std::uint8_t flags = in.byte();
    const double step = flags & 1 ? in.raw_double() : 0.0;
    vam::ModePath path;
    double length = 0.0;
    while (!in.empty() && path.waypoints.size() < 64) {
        vam::Waypoint w;
        w.mode = vam::ActuatingMode::from_mask(in.byte() & 7u);
        const std::uint8_t kind = in.byte() % 4;
        if (kind == 0 && !path.waypoints.empty()) {
            w.pose = path.waypoints.back().pose;  // a switch: the same pose, bit for bit
        } else {
            w.pose = vam::Pose{in.mixed(0.0, 10.0), in.mixed(-1.0, 9.0), in.mixed(-3.2, 3.2)};
        }
        if (!path.waypoints.empty() && std::isfinite(w.pose.x) && std::isfinite(w.pose.y) &&
            std::isfinite(w.pose.phi)) {
            const double d = vam::pose_distance(path.waypoints.back().pose, w.pose, rho);
            if (d <= kMaxLength - length) {
                length += d;
            } else if (!(d >= kHuge)) {
                break;
            }
        }
        path.waypoints.push_back(w);
    }
    const std::optional<vam::Pose> start =
        flags & 2 && !path.waypoints.empty() ? std::optional<vam::Pose>(path.waypoints.front().pose) : std::nullopt;
    try {
        const vam::PathCheck check = vam::verify_path(evaluator, path, step, start);
        VAM_FUZZ_REQUIRE(check.ok == check.reason.empty());
        VAM_FUZZ_REQUIRE(check.samples >= 1);
        VAM_FUZZ_REQUIRE(!std::isnan(check.min_inv_kappa) && !std::isnan(check.max_psi_deg));
        // Every waypoint is sampled in its own mode: an invalid one fails the path.
        for (const auto& w : path.waypoints) {
            if (!evaluator.is_valid(w.pose, w.mode)) VAM_FUZZ_REQUIRE(!check.ok);
        }
        if (check.ok) VAM_FUZZ_REQUIRE(check.min_inv_kappa > evaluator.thresholds().min_inv_kappa);
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
    }
    return 0;
}
