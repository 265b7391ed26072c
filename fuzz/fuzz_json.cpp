// The geometry file reader (Geometry::from_json, docs/conventions.md section 1) on arbitrary bytes:
// it may only throw vam::Error(InvalidInput); an accepted geometry must make a valid
// Mechanism and survive a round trip through to_json unchanged.

#include <string>

#include "fuzz_support.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    vam::Geometry g;
    try {
        g = vam::Geometry::from_json(text, "geometry");
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
        VAM_FUZZ_REQUIRE(e.field().rfind("geometry", 0) == 0);
        return 0;
    }
    const vam::Mechanism m(g);  // from_json validated it: must not throw
    VAM_FUZZ_REQUIRE(m.characteristic_length() > 0.0);
    const vam::Geometry again = vam::Geometry::from_json(g.to_json(), "round trip");
    for (int i = 0; i < 3; ++i) {
        VAM_FUZZ_REQUIRE(again.base_points[i] == g.base_points[i]);
        VAM_FUZZ_REQUIRE(again.platform_points[i] == g.platform_points[i]);
        VAM_FUZZ_REQUIRE(again.proximal_lengths[i] == g.proximal_lengths[i]);
        VAM_FUZZ_REQUIRE(again.distal_lengths[i] == g.distal_lengths[i]);
    }
    VAM_FUZZ_REQUIRE(again.working_mode == g.working_mode && again.drive == g.drive);
    return 0;
}
