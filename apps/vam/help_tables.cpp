#include "help_tables.hpp"

#include <cstddef>

#include "vam/kinematics/actuating_mode.hpp"

namespace vam::cli {
namespace {

// When a column of `vam indices` is written.
enum class IndicesGroup { Always, Feasibility, Torque, Deflection };

struct IndicesColumn {
    const char* name;
    IndicesGroup group;
    const char* meaning;
};

// Every output column of `vam indices`, in the order it writes them: the header and the
// help text both come from this list.
constexpr IndicesColumn kIndicesColumns[] = {
    {"x", IndicesGroup::Always, "the row's pose, as read"},
    {"y", IndicesGroup::Always, ""},
    {"phi_deg", IndicesGroup::Always, ""},
    {"mode", IndicesGroup::Always, "actuating mode 1-8 (a row of mode 0 gives eight rows, modes 1 to 8)"},
    {"reachable", IndicesGroup::Always, "1 when every leg reaches the pose, else 0"},
    {"inv_kappa", IndicesGroup::Always, "kappa_F^-1, the inverse condition number of the mode's Jacobian (0 where unreachable)"},
    {"psi_deg", IndicesGroup::Always, "the mode's transmission angle psi, degrees (90 where unreachable)"},
    {"valid", IndicesGroup::Always, "1 when the pose meets the thresholds (and the limits, scene and torque limit) in the mode"},
    {"within_limits", IndicesGroup::Feasibility, "1 when every joint lies within its limits"},
    {"collision_free", IndicesGroup::Feasibility, "1 when no link or the platform meets an obstacle"},
    {"static_torque_ratio", IndicesGroup::Torque,
     "max |tau_i| / max_torque of the static load in the mode (empty where no static torques exist)"},
    {"dx", IndicesGroup::Deflection, "P's deflection under the process wrench in the mode, geometry units and degrees"},
    {"dy", IndicesGroup::Deflection, ""},
    {"dphi_deg", IndicesGroup::Deflection, "(empty where the compliance is unbounded)"},
};

bool written(IndicesGroup group, const IndicesColumnSet& set) {
    switch (group) {
        case IndicesGroup::Always: return true;
        case IndicesGroup::Feasibility: return set.feasibility;
        case IndicesGroup::Torque: return set.torque;
        case IndicesGroup::Deflection: return set.deflection;
    }
    return false;
}

const char* group_condition(IndicesGroup group) {
    switch (group) {
        case IndicesGroup::Always: return "always";
        case IndicesGroup::Feasibility: return "with joint limits or a scene";
        case IndicesGroup::Torque: return "with a torque limit (the geometry's dynamics.max_torque)";
        case IndicesGroup::Deflection: return "with --process-wrench";
    }
    return "";
}

}  // namespace

std::string indices_header(const IndicesColumnSet& set) {
    std::string header;
    for (const IndicesColumn& c : kIndicesColumns) {
        if (!written(c.group, set)) continue;
        if (!header.empty()) header += ',';
        header += c.name;
    }
    return header;
}

std::string indices_columns_help() {
    std::string text = "Output columns (CSV, one row per pose and mode, booleans 0/1), in this order:";
    const std::size_t n = sizeof kIndicesColumns / sizeof kIndicesColumns[0];
    std::size_t i = 0;
    while (i < n) {
        // The columns that share a group and a meaning go on one line: "x,y,phi_deg".
        const IndicesGroup group = kIndicesColumns[i].group;
        std::string names = kIndicesColumns[i].name, meaning = kIndicesColumns[i].meaning;
        std::size_t j = i + 1;
        while (j < n && kIndicesColumns[j].group == group && kIndicesColumns[j - 1].group == group &&
               (std::string(kIndicesColumns[j].meaning).empty() || std::string(kIndicesColumns[j].meaning)[0] == '(')) {
            names += std::string(",") + kIndicesColumns[j].name;
            if (kIndicesColumns[j].meaning[0] != '\0') meaning += std::string(" ") + kIndicesColumns[j].meaning;
            ++j;
        }
        text += "\n  " + names + ": " + meaning;
        if (group != IndicesGroup::Always) text += std::string(" [") + group_condition(group) + "]";
        i = j;
    }
    return text;
}

std::string actuating_modes_help() {
    std::string text = "Actuating modes (the paper's Table 1): the joint each leg drives\n  mode  leg 1   leg 2   leg 3";
    for (const ActuatingMode& mode : all_actuating_modes()) {
        std::string row = std::to_string(mode.number());
        row.resize(6, ' ');  // under "mode  "
        const auto joints = mode.driven_joints();
        for (int leg = 0; leg < 3; ++leg) {
            std::string cell = std::string(to_string(joints[leg])) + std::to_string(leg + 1);
            if (leg < 2) cell.resize(8, ' ');  // under "leg 1   "
            row += cell;
        }
        text += "\n  " + row;
    }
    text += "\n  alpha_i: the first joint (link A_iB_i); delta_i: the second, through the parallelogram"
            "\n  (link A_iE_i); under the parallelogram drive the motor of a delta leg turns theta_i = alpha_i + delta_i.";
    return text;
}

}  // namespace vam::cli
