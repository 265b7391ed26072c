#include "workspace.hpp"

#include <cstdint>
#include <memory>
#include <string>

#include <pybind11/numpy.h>

#include "vam/io/workspace_document.hpp"
#include "convert.hpp"
#include "mechanism.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/workspace.hpp"

namespace vam::python {
namespace {

// Node coordinates along x (count nx) or y (count ny) of a grid.
py::array_t<double> axis(const PositionGrid& grid, bool along_x) {
    const int n = along_x ? grid.nx : grid.ny;
    py::array_t<double> a(n);
    double* out = a.mutable_data();
    for (int i = 0; i < n; ++i) out[i] = along_x ? grid.node(i, 0).x() : grid.node(0, i).y();
    return a;
}

py::dict grid_axes(const PositionGrid& grid) {
    py::dict d;
    d["x"] = axis(grid, true);
    d["y"] = axis(grid, false);
    d["step"] = grid.step;
    return d;
}

// Figures 3-4: per criterion and per row of Table 3 (modes 1-8, VAM), the shade of
// every node as an (ny, nx) array: 0 phi cannot sweep the range, 1 it can but the
// criterion fails at some phi, 2 good at every phi.
py::dict figure_maps(const DextrousMap& map) {
    py::dict d = grid_axes(map.grid);
    const std::vector<py::ssize_t> shape{map.grid.ny, map.grid.nx};
    py::array_t<bool> sweepable(shape);
    std::copy(map.sweepable.begin(), map.sweepable.end(), reinterpret_cast<std::uint8_t*>(sweepable.mutable_data()));
    d["sweepable"] = sweepable;
    py::dict shades;
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        py::dict per_choice;
        for (int k = 0; k < 9; ++k) {
            const ModeChoice choice = vam::io::choice_at(k);
            py::array_t<std::uint8_t> shade(shape);
            std::uint8_t* out = shade.mutable_data();
            for (std::size_t node = 0; node < map.grid.size(); ++node) {
                out[node] = static_cast<std::uint8_t>(map.shade(node, c, choice));
            }
            per_choice[py::str(choice.label())] = shade;
        }
        shades[py::str(to_string(c))] = per_choice;
    }
    d["shade"] = shades;
    return d;
}

// Table 2: per criterion, whether it holds in each mode at every node, (ny, nx, 8).
py::dict slice_maps(const WorkspaceSlice& slice) {
    py::dict d = grid_axes(slice.grid);
    d["phi_deg"] = rad_to_deg(slice.phi);
    py::dict holds;
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        py::array_t<bool> a({py::ssize_t{slice.grid.ny}, py::ssize_t{slice.grid.nx}, py::ssize_t{8}});
        bool* out = a.mutable_data();
        for (const CriterionModes& modes : slice.holds) {
            const ModeSet set = modes[static_cast<std::size_t>(c)];
            for (const ActuatingMode m : all_actuating_modes()) *out++ = set.contains(m);
        }
        holds[py::str(to_string(c))] = a;
    }
    d["holds"] = holds;
    return d;
}

py::dict workspace_tables(const PyMechanism& self, int grid, double phi_step_deg, double phi_deg,
                          const std::string& table, const std::string& index, double length, double min_inv_kappa,
                          double max_psi, int threads, bool maps) {
    if (table != "2" && table != "3" && table != "both") {
        throw_invalid("table", "must be \"2\", \"3\" or \"both\", got \"" + table + "\"");
    }
    // As `vam workspace`: --index names the index whose normalising length --length
    // sets; the other keeps its default.
    vam::io::WorkspaceRun run;
    run.options.thresholds = thresholds_from(min_inv_kappa, max_psi);
    const IndexOptions chosen = index_options_from(index, length);
    (chosen.index == ConditionIndex::J ? run.options.kappa_j_length : run.options.kappa_a_length) =
        chosen.normalizing_length;
    run.options.grid = grid;
    run.options.threads = threads;
    run.options.validate();
    require_finite("phi_deg", phi_deg);
    run.phi_deg = phi_deg;
    run.sweep.step_deg = phi_step_deg;
    run.sweep.validate();
    run.drive = self.model().geometry().drive;
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        run.length[static_cast<std::size_t>(c)] = run.options.index_options(c).length(self.model());
    }

    std::unique_ptr<WorkspaceSlice> slice;
    std::unique_ptr<DextrousMap> map;
    std::unique_ptr<RdwTable> rdw;
    {
        py::gil_scoped_release release;
        if (table != "3") {
            slice = std::make_unique<WorkspaceSlice>(compute_workspace_slice(self.model(), deg_to_rad(phi_deg), run.options));
        }
        if (table != "2") {
            map = std::make_unique<DextrousMap>(compute_dextrous_map(self.model(), run.sweep, run.options));
            rdw = std::make_unique<RdwTable>(regular_dextrous_workspace_table(*map, run.options.threads));
        }
    }
    py::dict d = to_python(vam::io::workspace_document(run, slice.get(), rdw.get()));
    if (maps) {
        py::dict m;
        if (slice) m["table2"] = slice_maps(*slice);
        if (map) m["figures"] = figure_maps(*map);
        d["maps"] = m;
    }
    return d;
}

}  // namespace

void bind_workspace(py::module_&, py::class_<PyMechanism>& mechanism) {
    mechanism.def("workspace_tables", &workspace_tables, py::arg("grid") = 801, py::arg("phi_step_deg") = 1.0,
                  py::kw_only(), py::arg("phi_deg") = 17.5, py::arg("table") = "both", py::arg("index") = "J",
                  py::arg("length") = 0.0, py::arg("min_inv_kappa") = 0.15, py::arg("max_psi") = 75.0,
                  py::arg("threads") = 2, py::arg("maps") = true,
                  R"doc(The paper's Tables 2 and 3 for this mechanism, and the maps of Figures 3-4.

grid: positions along the longer side of the box (square cells), 10 to 4001.
phi_step_deg: the orientation step of Table 3 over [5, 25] degrees.
phi_deg: Table 2's orientation. table: "2", "3" or "both".
index, length: the --index/--length of `vam workspace` (the length of that index;
    the other keeps its default). min_inv_kappa, max_psi: the thresholds.
threads: worker threads. maps: also return the per-node arrays.

Returns the document `vam workspace --json` writes: table2[criterion][mode] (area
ratio in %), table2_union_area, table3[criterion][mode or "VAM"] (RDW radius),
table3_centres, reachability_bound, method, settings and paper (the paper's
values); criteria "psi", "kappa_J", "kappa_A". With maps=True, also "maps":
  "table2": {"x", "y", "step", "phi_deg", "holds": {criterion: bool (ny, nx, 8)}}
      whether the criterion holds in modes 1..8 at node [iy, ix];
  "figures": {"x", "y", "step", "sweepable": bool (ny, nx),
      "shade": {criterion: {"1".."8", "VAM": uint8 (ny, nx)}}}, the shades of
      Figures 3 and 4: 0 phi cannot sweep [5, 25] deg, 1 it can but the criterion
      fails at some phi, 2 good at every phi.
The computation runs in C++ with the GIL released.)doc");
}

}  // namespace vam::python
