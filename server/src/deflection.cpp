#include "deflection.hpp"

#include "vam/elastostatics/compliance.hpp"
#include "vam/base/error.hpp"

namespace vam::server {

nlohmann::json deflection_document(const Mechanism& mechanism, const std::vector<Pose>& poses, int mode,
                                   const Eigen::Vector3d& wrench) {
    if (!mechanism.geometry().elastostatics)
        throw_invalid("process_wrench",
                      "needs an elastostatics object in the served geometry (docs/elastostatics.md); it has none");
    const ElastostaticModel model(mechanism);
    ElastostaticData data;
    const double unit = model.length_unit();
    const auto entry = [unit](const ModeDeflection& d) -> nlohmann::json {
        if (!d.bounded()) return nullptr;
        return {d.displacement.x() / unit, d.displacement.y() / unit, rad_to_deg(d.displacement.z())};
    };
    nlohmann::json out = nlohmann::json::array();
    for (const Pose& pose : poses) {
        if (mode != 0) {
            out.push_back(entry(deflection(model, data, pose, ActuatingMode::from_number(mode), wrench)));
            continue;
        }
        nlohmann::json modes = nlohmann::json::array();
        for (const ModeDeflection& d : deflections(model, data, pose, wrench)) modes.push_back(entry(d));
        out.push_back(std::move(modes));
    }
    return out;
}

}  // namespace vam::server
