#include "deflection_columns.hpp"

#include "vam/io/number_format.hpp"
#include "vam/kinematics/error.hpp"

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

}  // namespace vam::cli
