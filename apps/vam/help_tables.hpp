#pragma once
// Tables that the vam program's help texts print from the code they describe: the output
// columns of `vam indices` (the same list writes its header), and the paper's Table 1,
// the joint each leg drives in each actuating mode (docs/conventions.md section 1).

#include <string>

namespace vam::cli {

/// The optional column groups of `vam indices`, in the order they follow `valid`.
struct IndicesColumnSet {
    bool feasibility = false;  ///< joint limits or a scene: within_limits,collision_free
    bool torque = false;       ///< a torque limit (dynamics.max_torque): static_torque_ratio
    bool deflection = false;   ///< --process-wrench: dx,dy,dphi_deg
};

/// The header line of `vam indices`' output for `set`, without the newline.
std::string indices_header(const IndicesColumnSet& set);

/// The help text's list of `vam indices`' output columns, each with its meaning and when
/// it is written.
std::string indices_columns_help();

/// The paper's Table 1 as help text: each actuating mode 1-8 and the joint each leg
/// drives, from ActuatingMode::driven_joints().
std::string actuating_modes_help();

}  // namespace vam::cli
