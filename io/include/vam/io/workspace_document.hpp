#pragma once
// The document `vam workspace --json` writes: the project's Tables 2 and 3, how they
// were found, and the paper's values beside them. The Python module returns the same.

#include <array>

#include <nlohmann/json.hpp>

#include "vam/validity/workspace.hpp"

namespace vam::io {

/// What a workspace run was asked for.
struct WorkspaceRun {
    WorkspaceOptions options;  ///< thresholds, normalising lengths, grid
    OrientationSweep sweep;    ///< Table 3's orientation range
    double phi_deg = 17.5;     ///< Table 2's orientation
    DriveModel drive = DriveModel::Relative;
    std::array<double, kWorkspaceCriterionCount> length{};  ///< the normalising length used, per criterion
};

/// The paper's value: table 2 or 3, column of `criterion`, row k (0..7: mode k+1; 8: the VAM).
double paper_value(int table, WorkspaceCriterion criterion, int k);
/// Row k of the tables: mode k+1, or the VAM for k = 8.
ModeChoice choice_at(int k);

/// "table2", "table2_union_area" (with a slice), "table3", "table3_centres",
/// "reachability_bound" (with a table), "method", "settings" and "paper".
nlohmann::json workspace_document(const WorkspaceRun& run, const WorkspaceSlice* slice, const RdwTable* rdw);

}  // namespace vam::io
