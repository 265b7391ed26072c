// The scene file reader (Scene::from_json, docs/conventions.md section 7) on arbitrary bytes: it may
// only throw vam::Error(InvalidInput) naming the scene; an accepted scene survives a
// round trip through to_json, and its feasibility checks of poses and motions finish
// with a named cause or a finite certificate, never NaN.

#include <cmath>
#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "vam/base/error.hpp"
#include "vam/collision/feasibility.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::shared_ptr<vam::Scene> scene;
    try {
        scene = std::make_shared<vam::Scene>(vam::Scene::from_json(text, "scene"));
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
        VAM_FUZZ_REQUIRE(e.field().rfind("scene", 0) == 0);
        return 0;
    }
    const vam::Scene again = vam::Scene::from_json(scene->to_json(), "round trip");
    VAM_FUZZ_REQUIRE(again.obstacles.size() == scene->obstacles.size());
    VAM_FUZZ_REQUIRE(again.link_radius == scene->link_radius && again.clearance == scene->clearance);
    const vam::Mechanism m;
    const vam::Feasibility f(m, scene);
    const vam::Pose home{5.0, 2.8867513459481287, 0.0}, other{4.2, 0.25, vam::deg_to_rad(10.0)};
    for (const vam::Pose& p : {home, other}) {
        const vam::FeasibilityReport r = f.check(p);
        VAM_FUZZ_REQUIRE(!std::isnan(r.distance));
        VAM_FUZZ_REQUIRE(r.feasible() == r.cause.empty());
    }
    const vam::MotionFeasibility mf = f.check_motion(home, other);
    VAM_FUZZ_REQUIRE(mf.certified >= 0.0 && mf.certified <= 1.0);
    VAM_FUZZ_REQUIRE(!mf.feasible || mf.certified == 1.0);
    return 0;
}
