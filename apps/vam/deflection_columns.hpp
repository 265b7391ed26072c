#pragma once
// P's deflection under the process wrench (--process-wrench, docs/elastostatics.md) for
// the vam program's outputs: d = C w in every mode, in geometry units and degrees.

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "vam/elastostatics/compliance.hpp"
#include "vam/validity/workspace.hpp"
#include "vam/requests/values.hpp"

namespace vam::cli {

class ProcessDeflection {
public:
    /// The wrench of the option `key` of `values` on `mechanism`; null when not given.
    /// Throws vam::Error(InvalidInput) naming the option when the geometry has no
    /// elastostatics object (`geometry` names it in the message).
    static std::unique_ptr<ProcessDeflection> from(const requests::OptionValues& values, const std::string& key,
                                                   const Mechanism& mechanism, const std::string& geometry);

    ProcessDeflection(const Mechanism& mechanism, const Eigen::Vector3d& wrench);

    /// The deflection of every mode at `pose` (index = mode number - 1).
    const std::array<ModeDeflection, 8>& evaluate(const Pose& pose);
    /// Of one mode, or all eight when `mode` is 0 (then as evaluate()).
    void evaluate(const Pose& pose, int mode);
    /// ",dx,dy,dphi_deg" of `mode` from the last evaluate() in geometry units and
    /// degrees; ",,," where C is unbounded (unreachable pose, parallel singularity),
    /// as the CSV leaves a quantity that does not exist.
    void append_csv(std::string& out, int mode) const;
    /// |(dx, dy)| of `mode` from the last evaluate(), geometry units; +infinity where unbounded.
    double translation(int mode) const;

    const ElastostaticModel& model() const noexcept { return model_; }
    const Eigen::Vector3d& wrench() const noexcept { return wrench_; }

private:
    ElastostaticModel model_;
    Eigen::Vector3d wrench_;
    ElastostaticData data_;
    std::array<ModeDeflection, 8> last_{};
};

/// |(dx, dy)| under the process wrench at every node of a grid over the reachable box at
/// one orientation, per mode and for the VAM (the smallest over the modes), in geometry
/// units; +infinity where unbounded (docs/elastostatics.md).
struct DeflectionMap {
    PositionGrid grid;
    double phi = 0.0;  ///< radians
    /// translation[n - 1][node] for mode n; translation[8][node] the VAM's.
    std::array<std::vector<double>, 9> translation;
    /// The mode of the VAM's value at each node (the lowest-numbered of equal ones); 0 where none is bounded.
    std::vector<int> best;
};

/// The map at `phi` (radians) on `grid` nodes along the longer side of the reachable box.
DeflectionMap deflection_map(ProcessDeflection& deflection, double phi, int grid);

}  // namespace vam::cli
