// vam.Roadmap: build a prepared roadmap once, save and load it, plan many queries on it
// (docs/conventions.md section 13), from several threads at once.

#include <cmath>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "convert.hpp"
#include "plan.hpp"
#include "vam/io/files.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/roadmap_repair_document.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/requests/plan.hpp"

namespace vam::python {
namespace {

using planner::PreparedRoadmap;

/// vam.Roadmap: a prepared roadmap, and when it was loaded for another scene than its
/// file's, what repairing it for that scene re-checked and dropped (plan.json's
/// "roadmap_repair").
struct Roadmap {
    PreparedRoadmap roadmap;
    std::optional<nlohmann::json> repair;
};

std::string path_text(const py::handle& path, const std::string& what) {
    if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__"))
        throw_invalid(what, "must be a path (str or os.PathLike), got " + py::repr(path).cast<std::string>());
    return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

Roadmap build(const py::kwargs& kwargs) {
    requests::OptionValues values("build", requests::Spelling::Python, false, true);
    for (const auto item : kwargs) {
        const std::string key = py::str(item.first).cast<std::string>();
        if (item.second.is_none()) continue;  // None: the default
        values.set_by_name(key, json_value(item.second, key), requests::kPython);
    }
    std::vector<requests::OptionWarning> warnings;
    const requests::RoadmapBuildJob job = [&] {
        try {
            return requests::read_roadmap_build(values, warnings);
        } catch (const Error& e) {  // an input file that cannot be read is invalid input here
            if (e.kind() == Error::Kind::Io) throw Error(Error::Kind::InvalidInput, e.field(), e.reason());
            throw;
        }
    }();
    for (const requests::OptionWarning& w : warnings) warn({w.text}, WarningKind::Option);
    py::gil_scoped_release release;
    return Roadmap{PreparedRoadmap::build(job.settings, job.options), std::nullopt};
}

Roadmap load(const py::object& path, const py::object& scene) {
    std::string name;
    const std::string bytes = read_input_file(path, "path", name);
    Roadmap r{PreparedRoadmap::from_bytes(bytes, name), std::nullopt};
    if (scene.is_none()) return r;
    PlanningSettings s = r.roadmap.settings();
    s.scene = scene_from(scene);
    if (r.roadmap.difference(s).empty()) return r;
    // Only the scene differs (the rest is the file's): repaired for it, as vam plan
    // --roadmap --scene does.
    planner::RoadmapRepair report;
    const std::size_t poses = r.roadmap.stats().poses;
    {
        py::gil_scoped_release release;
        r.roadmap = r.roadmap.repaired(s, &report);
    }
    r.repair = io::roadmap_repair_document(report, poses);
    return r;
}

py::dict roadmap_plan(const Roadmap& roadmap, const py::object& start, const py::object& goal, const py::kwargs& kwargs) {
    // The request layer reads the query as vam.plan's, on the roadmap's own settings.
    requests::OptionValues values("plan", requests::Spelling::Python, false, false);
    values.set("start", json_value(start, "start"));
    values.set("goal", json_value(goal, "goal"));
    for (const auto item : kwargs) {
        const std::string key = py::str(item.first).cast<std::string>();
        if (key != "switch_cost" && key != "start_mode" && key != "goal_mode" && key != "seed")
            throw_invalid(key, "unknown keyword argument (expected switch_cost, start_mode, goal_mode, seed)");
        if (!item.second.is_none()) values.set(key, json_value(item.second, key));
    }
    requests::PlanContext context;
    context.front_end = requests::kPython;
    context.base = roadmap.roadmap.settings();
    context.roadmap = std::make_shared<const PreparedRoadmap>(roadmap.roadmap);  // shares the roadmap's data
    context.roadmap_source = "roadmap";
    context.demonstration_without_ends = false;
    const requests::PlanJob job = requests::read_plan_job(values, context);
    nlohmann::json document;
    {
        py::gil_scoped_release release;  // queries only read the roadmap
        document = requests::run_plan_job(job).document;
    }
    if (roadmap.repair) document["roadmap_repair"] = *roadmap.repair;
    return to_python(document);
}

py::dict stats(const Roadmap& r) { return to_python(requests::roadmap_stats_document(r.roadmap)); }

}  // namespace

void bind_roadmap(py::module_& m) {
    py::class_<Roadmap> rm(m, "Roadmap", R"doc(A prepared mode-switching roadmap of the whole workspace
(docs/conventions.md section 13): built once for a mechanism, thresholds and scene, saved
to one file, and queried in milliseconds. Queries release the GIL and may run from
several threads at once.)doc");
    rm.def_static("build", &build,
                  R"doc(Keyword arguments: geometry=None, scene=None, time=10, samples=None, seed=1, neighbours=15,
max_memory=160, index="J", length=0, min_inv_kappa=0.15, max_psi=75, as `vam roadmap build`'s
flags (vam.options("build") lists them with their bounds).
Build a roadmap: poses drawn for `time` seconds, or `samples` poses (then the result
depends on the seed alone), each joined to its `neighbours` nearest in every mode where
the motion check of a plan passes. geometry, scene, index and thresholds as vam.plan.)doc");
    rm.def(
        "save",
        [](const Roadmap& r, const py::object& path) {
            const std::string file = path_text(path, "path");
            py::gil_scoped_release release;
            io::write_file_atomically(file, r.roadmap.to_bytes());
        },
        py::arg("path"),
        R"doc(Write the roadmap file through the writer every vam output uses: a regular file is
written to a temporary name beside it and renamed into place (its permissions kept, a
symlink written through); a device or FIFO is written in place, never replaced.)doc");
    rm.def_static("load", &load, py::arg("path"), py::kw_only(), py::arg("scene") = py::none(),
                  R"doc(Read a roadmap file; a damaged, truncated or other-version file is ValueError naming the
cause. scene: None (the file's), or a scene (path or dict, as vam.plan's). A scene other
than the file's repairs the roadmap for it in memory, as `vam plan --roadmap --scene`
does: only the poses and motions the changed obstacles can touch are re-checked, and what
fails is dropped; rm.repair then holds the counts, and every rm.plan dict carries them as
"roadmap_repair".)doc");
    rm.def("plan", &roadmap_plan, py::arg("start"), py::arg("goal"),
           R"doc(Keyword arguments: switch_cost=1, start_mode=0, goal_mode=0, seed=1, as vam.plan's.
Plan from start to goal, each (x, y, phi_deg), on the roadmap: the dict of vam.plan
(plan.json's fields, planner "roadmap"); the path passed the exact re-check.)doc");
    rm.def_property_readonly("stats", &stats, "What the roadmap holds and how it was built.");
    rm.def("__repr__", [](const Roadmap& r) {
        const planner::RoadmapStats& s = r.roadmap.stats();
        const vam::PlanningSettings& settings = r.roadmap.settings();
        return "<vam.Roadmap: " + std::to_string(s.poses) + " poses, " + std::to_string(s.nodes) + " nodes, " +
               std::to_string(s.motion_edges) + " motion edges, " + std::to_string(s.switch_edges) +
               " switch edges; min_inv_kappa " + number_text(settings.thresholds.min_inv_kappa) + ", max_psi " +
               number_text(settings.thresholds.max_psi_deg) +
               (settings.scene ? ", a scene of " + std::to_string(settings.scene->obstacles.size()) + " obstacles" : "") +
               (r.repair ? ", repaired for it" : "") + ">";
    });
    rm.def_property_readonly(
        "repair", [](const Roadmap& r) -> py::object { return r.repair ? to_python(*r.repair) : py::none(); },
        R"doc(None, or when load() repaired the roadmap for another scene, what the repair did: the
dict of plan.json's "roadmap_repair" (obstacles_added, obstacles_removed, full, poses,
poses_checked, poses_dropped, nodes_dropped, edges_checked, motion_edges_dropped,
time_s).)doc");
}

}  // namespace vam::python
