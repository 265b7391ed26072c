// Geometry values straight from the fuzzer's bytes (any double, NaN included), then
// poses: a Geometry is either rejected by vam::Error(InvalidInput) or makes a Mechanism
// whose indices are always in range and never NaN (docs/conventions.md section 3), at any pose.

#include <cmath>

#include "fuzz_support.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace {

void check_indices(const vam::ModeIndices& m) {
    VAM_FUZZ_REQUIRE(m.inv_kappa >= 0.0 && m.inv_kappa <= 1.0);
    VAM_FUZZ_REQUIRE(m.cos_psi >= 0.0 && m.cos_psi <= 1.0);
    const double psi = m.psi_deg();
    VAM_FUZZ_REQUIRE(psi >= 0.0 && psi <= 90.0 + 1e-9);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    vam::fuzz::ByteReader in(data, size);
    vam::Geometry g;
    for (int i = 0; i < 3; ++i) {
        g.base_points[i] = vam::Vec2(in.mixed(-20.0, 20.0), in.mixed(-20.0, 20.0));
        g.platform_points[i] = vam::Vec2(in.mixed(-8.0, 8.0), in.mixed(-8.0, 8.0));
        g.proximal_lengths[i] = in.mixed(0.0, 10.0);
        g.distal_lengths[i] = in.mixed(0.0, 10.0);
        g.working_mode.sign[i] = in.byte() & 1 ? 1 : -1;
    }
    const std::uint8_t flags = in.byte();
    g.drive = flags & 1 ? vam::DriveModel::Parallelogram : vam::DriveModel::Relative;
    vam::IndexOptions options;
    options.index = flags & 2 ? vam::ConditionIndex::A : vam::ConditionIndex::J;
    try {
        const vam::Mechanism m(g);
        const vam::ModeEvaluator ev(m, options);
        const vam::Box2 box = m.reachable_box();
        vam::PoseEvaluation e;
        while (!in.empty()) {
            // Mostly inside the reachable box, where the legs can close; sometimes anything.
            const double u = in.in_range(0.0, 1.0), v = in.in_range(0.0, 1.0);
            vam::Pose p{box.lo.x() + u * (box.hi.x() - box.lo.x()), box.lo.y() + v * (box.hi.y() - box.lo.y()),
                        in.mixed(-7.0, 7.0)};
            if (in.byte() % 16 == 0) p.x = in.raw_double();
            ev.evaluate(p, e);
            for (const vam::ModeIndices& mi : e.modes) check_indices(mi);
            VAM_FUZZ_REQUIRE(e.reachable || e.valid.empty());
            const vam::ActuatingMode mode = vam::ActuatingMode::from_mask(in.byte() & 7u);
            const vam::ModeIndices one = ev.evaluate(p, mode);
            check_indices(one);
            VAM_FUZZ_REQUIRE(one.valid == e.valid.contains(mode));
            VAM_FUZZ_REQUIRE(ev.valid_modes(p) == e.valid);
        }
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
    }
    return 0;
}
