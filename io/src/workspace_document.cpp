#include "vam/io/workspace_document.hpp"

#include <string>

namespace vam::io {
namespace {

// The paper's Table 2 (phi = 17.5 deg) and Table 3 (phi in [5, 25] deg): kappa / psi
// columns, per mode 1..8 and (Table 3) the VAM last.
constexpr std::array<double, 8> kPaperTable2Kappa{{88.27, 75.33, 75.33, 75.33, 62.26, 62.26, 62.26, 52.15}};
constexpr std::array<double, 8> kPaperTable2Psi{{83.16, 71.93, 71.93, 71.93, 70.76, 70.76, 70.76, 71.86}};
constexpr std::array<double, 9> kPaperTable3Kappa{{1.89, 1.47, 1.47, 1.47, 1.45, 1.45, 1.45, 1.23, 2.60}};
constexpr std::array<double, 9> kPaperTable3Psi{{2.18, 1.65, 1.65, 1.65, 1.66, 1.66, 1.66, 1.35, 2.71}};

}  // namespace

double paper_value(int table, WorkspaceCriterion c, int k) {
    const bool psi = c == WorkspaceCriterion::Psi;
    if (table == 2) return psi ? kPaperTable2Psi[k] : kPaperTable2Kappa[k];
    return psi ? kPaperTable3Psi[k] : kPaperTable3Kappa[k];
}

ModeChoice choice_at(int k) {
    return k == 8 ? ModeChoice::vam() : ModeChoice::single(ActuatingMode::from_number(k + 1));
}

nlohmann::json workspace_document(const WorkspaceRun& run, const WorkspaceSlice* slice, const RdwTable* rdw) {
    nlohmann::json doc;
    if (slice) {
        for (WorkspaceCriterion c : kWorkspaceCriteria) {
            const auto ratios = slice->area_ratio_percent(c);
            for (int k = 0; k < 8; ++k) doc["table2"][to_string(c)][std::to_string(k + 1)] = ratios[k];
            doc["table2_union_area"][to_string(c)] = slice->area(c, ModeSet::all());
        }
    }
    if (rdw) {
        for (WorkspaceCriterion c : kWorkspaceCriteria) {
            for (int k = 0; k < 9; ++k) {
                const Disc& d = rdw->at(c, choice_at(k));
                const std::string label = choice_at(k).label();
                doc["table3"][to_string(c)][label] = d.radius;
                doc["table3_centres"][to_string(c)][label] = {d.centre.x(), d.centre.y()};
            }
        }
        const Disc& bound = rdw->reachability;
        doc["reachability_bound"] = {{"radius", bound.radius}, {"centre", {bound.centre.x(), bound.centre.y()}}};
    }
    doc["method"] = {
        {"table2", "grid of nodes over the reachable box at phi; ratio of node counts"},
        {"table3", "grid of nodes; per node, phi sampled over the range with both ends included and the sweep's "
                   "reachability checked exactly; largest disc of good nodes by an exact Euclidean distance "
                   "transform of the bad nodes (outside the grid counts as bad), radius = step * (distance in "
                   "nodes to the nearest bad node), centre searched over all nodes"}};
    doc["settings"] = {{"grid", run.options.grid},
                       {"phi_deg", run.phi_deg},
                       {"phi_range_deg", {run.sweep.lo_deg, run.sweep.hi_deg}},
                       {"phi_step_deg", run.sweep.step_deg},
                       {"min_inv_kappa", run.options.thresholds.min_inv_kappa},
                       {"max_psi_deg", run.options.thresholds.max_psi_deg},
                       {"lengths", {{"kappa_J", run.length[1]}, {"kappa_A", run.length[2]}}},
                       {"drive", to_string(run.drive)}};
    nlohmann::json paper;
    for (int k = 0; k < 9; ++k) {
        const std::string label = choice_at(k).label();
        if (k < 8) paper["table2"]["kappa"][label] = kPaperTable2Kappa[k], paper["table2"]["psi"][label] = kPaperTable2Psi[k];
        paper["table3"]["kappa"][label] = kPaperTable3Kappa[k];
        paper["table3"]["psi"][label] = kPaperTable3Psi[k];
    }
    doc["paper"] = paper;
    return doc;
}

}  // namespace vam::io
