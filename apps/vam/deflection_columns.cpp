#include "deflection_columns.hpp"

#include <limits>

#include "vam/io/number_format.hpp"
#include "vam/base/error.hpp"

namespace vam::cli {

std::unique_ptr<ProcessDeflection> ProcessDeflection::from(const requests::OptionValues& values, const std::string& key,
                                                           const Mechanism& mechanism, const std::string& geometry) {
    const std::optional<Eigen::Vector3d> wrench = values.triple(key);
    if (!wrench) return nullptr;
    if (!mechanism.geometry().elastostatics) {
        values.fail(key, "needs an elastostatics object in the geometry (docs/elastostatics.md); " +
                             (geometry.empty() ? std::string("the paper's geometry (no --geometry) has none")
                                               : geometry + " has none"));
    }
    return std::make_unique<ProcessDeflection>(mechanism, *wrench);
}

ProcessDeflection::ProcessDeflection(const Mechanism& mechanism, const Eigen::Vector3d& wrench)
    : model_(mechanism), wrench_(wrench) {}

const std::array<ModeDeflection, 8>& ProcessDeflection::evaluate(const Pose& pose) {
    last_ = deflections(model_, data_, pose, wrench_);
    return last_;
}

void ProcessDeflection::evaluate(const Pose& pose, int mode) {
    if (mode == 0) {
        evaluate(pose);
        return;
    }
    last_[static_cast<std::size_t>(mode - 1)] = deflection(model_, data_, pose, ActuatingMode::from_number(mode), wrench_);
}

void ProcessDeflection::append_csv(std::string& out, int mode) const {
    const ModeDeflection& d = last_[static_cast<std::size_t>(mode - 1)];
    if (!d.bounded()) {
        out += ",,,";
        return;
    }
    const double unit = model_.length_unit();
    out += ',' + io::format_double(d.displacement.x() / unit) + ',' + io::format_double(d.displacement.y() / unit) +
           ',' + io::format_double(rad_to_deg(d.displacement.z()));
}

double ProcessDeflection::translation(int mode) const {
    return last_[static_cast<std::size_t>(mode - 1)].translation() / model_.length_unit();
}

DeflectionMap deflection_map(ProcessDeflection& deflection, double phi, int grid) {
    DeflectionMap map;
    map.phi = phi;
    map.grid = PositionGrid::covering(deflection.model().mechanism().reachable_box(phi), grid);
    const std::size_t n = map.grid.size();
    for (auto& t : map.translation) t.assign(n, std::numeric_limits<double>::infinity());
    map.best.assign(n, 0);
    for (int iy = 0; iy < map.grid.ny; ++iy) {
        for (int ix = 0; ix < map.grid.nx; ++ix) {
            const Vec2 p = map.grid.node(ix, iy);
            const std::size_t i = map.grid.index(ix, iy);
            deflection.evaluate(Pose{p.x(), p.y(), phi});
            for (int mode = 1; mode <= 8; ++mode) {
                const double t = deflection.translation(mode);
                map.translation[static_cast<std::size_t>(mode - 1)][i] = t;
                if (t < map.translation[8][i]) {
                    map.translation[8][i] = t;
                    map.best[i] = mode;
                }
            }
        }
    }
    return map;
}

}  // namespace vam::cli
