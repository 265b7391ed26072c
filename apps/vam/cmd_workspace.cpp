// vam workspace: the paper's Tables 2 and 3 beside the project's numbers, and the
// maps of its Figures 3 and 4 as SVG (docs/conventions.md sections 4 and 6).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_output.hpp"
#include "commands.hpp"
#include "deflection_columns.hpp"
#include "flag_names.hpp"
#include "option_limits.hpp"
#include "table_flags.hpp"
#include "vam/io/workspace_document.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/payload_map.hpp"
#include "vam/validity/workspace.hpp"
#include "vam/render/banded_map_svg.hpp"
#include "vam/render/scene_svg.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam::cli {
namespace {

using nlohmann::json;

/// The options of `vam workspace`, read from the table's flags by the request layer.
struct WorkspaceArgs {
    std::string geometry_path, scene_path;  // as given; empty: none
    std::string table;
    double phi_deg = 0.0;
    int grid = 0;
    double phi_step_deg = 0.0;
    int threads = 0;
    std::string svg_dir;
    std::string json_path;
};

std::string fixed(double v, int decimals, bool sign = false) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, sign ? "%+.*f" : "%.*f", decimals, v);
    return buffer;
}

std::string brief(double v) {  // for text: 0.15 rather than %.17g's 0.14999999999999999
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return buffer;
}

std::string pad(const std::string& s, std::size_t width, bool left = false) {
    if (s.size() >= width) return s;
    return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

struct Context {
    Mechanism mechanism;
    WorkspaceOptions options;
    OrientationSweep sweep;
    IndexOptions index;  // the --index/--length choice, for the combined map at Table 2's phi
    double length[kWorkspaceCriterionCount] = {0.0, 0.0, 0.0};  // normalising length per criterion
    bool paper = true;  // the paper's model (geometry, thresholds, lengths): its numbers compare
};

std::string criterion_text(const Context& ctx, WorkspaceCriterion c) {
    const Thresholds& t = ctx.options.thresholds;
    if (c == WorkspaceCriterion::Psi) return "psi < " + brief(t.max_psi_deg) + " deg";
    return std::string("kappa_F^-1(") + (c == WorkspaceCriterion::KappaJ ? "J" : "A") + ", L = " +
           brief(ctx.length[static_cast<int>(c)]) + ") > " + brief(t.min_inv_kappa);
}

// The same, typeset for a picture's title (κ_F⁻¹, ψ, degrees).
std::string criterion_title(const Context& ctx, WorkspaceCriterion c) {
    const Thresholds& t = ctx.options.thresholds;
    if (c == WorkspaceCriterion::Psi) return "\u03c8 < " + brief(t.max_psi_deg) + "\u00b0";
    return std::string("\u03ba_F\u207b\u00b9(") + (c == WorkspaceCriterion::KappaJ ? "J" : "A") + ", L = " +
           brief(ctx.length[static_cast<int>(c)]) + ") > " + brief(t.min_inv_kappa);
}

// Prints "[vam workspace] label: 10% 20% ... 100%" on stderr as the work proceeds.
std::function<void(double)> progress_printer(const std::string& label) {
    auto shown = std::make_shared<int>(-1);
    return [label, shown](double fraction) {
        if (quiet()) return;
        const int tenth = static_cast<int>(std::floor(fraction * 10.0 + 1e-9));
        if (tenth <= *shown) return;
        if (*shown < 0) std::cerr << "vam workspace: " << label << ":";
        *shown = tenth;
        std::cerr << " " << tenth * 10 << "%" << (tenth == 10 ? "\n" : "") << std::flush;
    };
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void report_table2(const Context& ctx, const WorkspaceSlice& slice, double seconds, std::ostream& out) {
    out << "Table 2: workspace size ratio [%] of each AM to the VAM, phi = " << brief(rad_to_deg(slice.phi))
        << " deg\n  grid " << slice.grid.nx << " x " << slice.grid.ny << " nodes over the reachable box, step "
        << fixed(slice.grid.step, 6) << "; area where the criterion holds in the AM / in at least one AM ("
        << fixed(seconds, 2) << " s)\n";
    out << "  criterion  AM    project" << (ctx.paper ? "    paper     diff" : "") << "   condition\n";
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        const auto ratios = slice.area_ratio_percent(c);
        for (int k = 0; k < 8; ++k) {
            const double paper = io::paper_value(2, c, k);
            out << "  " << pad(to_string(c), 9, true) << pad(std::to_string(k + 1), 4) << pad(fixed(ratios[k], 3), 11);
            if (ctx.paper) out << pad(fixed(paper, 2), 9) << pad(fixed(ratios[k] - paper, 3, true), 9);
            out << "   " << criterion_text(ctx, c) << "\n";
        }
    }
    out << "\n";
}

void report_table3(const Context& ctx, const DextrousMap& map, const RdwTable& rdw, double seconds, std::ostream& out) {
    const std::string range = "[" + brief(ctx.sweep.lo_deg) + ", " + brief(ctx.sweep.hi_deg) + "] deg";
    out << "Table 3: regular dextrous workspace (RDW) radius, phi in " << range << " every "
        << brief(ctx.sweep.step_deg) << " deg (ends included)\n  grid " << map.grid.nx << " x " << map.grid.ny
        << " nodes, step " << fixed(map.grid.step, 6) << "; largest disc of good nodes by an exact Euclidean distance"
        << " transform, centre searched over all nodes (" << fixed(seconds, 2) << " s)\n";
    out << "  criterion  AM    project" << (ctx.paper ? "   paper     diff" : "") << "   centre (x, y)      condition\n";
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        for (int k = 0; k < 9; ++k) {
            const Disc& d = rdw.at(c, io::choice_at(k));
            const double paper = io::paper_value(3, c, k);
            const std::string label = io::choice_at(k).label();
            out << "  " << pad(to_string(c), 9, true) << pad(label, 4) << pad(fixed(d.radius, 4), 11);
            if (ctx.paper) out << pad(fixed(paper, 2), 8) << pad(fixed(d.radius - paper, 4, true), 9);
            out << "   " << pad("(" + fixed(d.centre.x(), 3) + ", " + fixed(d.centre.y(), 3) + ")", 16, true) << "   "
                << criterion_text(ctx, c) << "\n";
        }
    }
    const Disc& bound = rdw.reachability;
    out << "  reachability only (phi can sweep " << range << "): radius " << fixed(bound.radius, 4) << " at ("
        << fixed(bound.centre.x(), 3) << ", " << fixed(bound.centre.y(), 3) << "); it bounds every RDW\n\n";
}

std::string figure_title(const Context& ctx, WorkspaceCriterion c, ModeChoice choice) {
    const std::string who = choice.is_vam() ? std::string("VAM")
                            : choice.mode().number() == 2 ? std::string("AM 2 (as AMs 3, 4)")
                            : choice.mode().number() == 5 ? std::string("AM 5 (as AMs 6, 7)")
                                                          : "AM " + choice.label();
    const std::string figure = c == WorkspaceCriterion::Psi ? "Fig. 4" : c == WorkspaceCriterion::KappaJ ? "Fig. 3" : "Fig. 3 (A index)";
    return figure + ": RDW, " + criterion_title(ctx, c) + ", " + who;
}

void add_svgs(const Context& ctx, const DextrousMap* map, const RdwTable* rdw, double table2_phi,
              const std::string& dir, io::OutputFiles& files, std::vector<std::filesystem::path>& created) {
    std::error_code ec;
    // The folders this run makes, so that a failed run takes them away again.
    for (std::filesystem::path p = std::filesystem::absolute(dir, ec); !ec && !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path()) {
        created.push_back(p);
        if (p == p.parent_path()) break;
    }
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) {
        throw Error(Error::Kind::Io, dir, "cannot create the SVG folder" + (ec ? ": " + ec.message() : std::string()));
    }
    const std::filesystem::path base(dir);
    if (map) {
        // The five panels of Figures 3 and 4; AMs 2,3,4 and 5,6,7 alike by symmetry.
        for (WorkspaceCriterion c : kWorkspaceCriteria) {
            for (int k : {8, 0, 1, 4, 7}) {
                const ModeChoice choice = io::choice_at(k);
                const std::string name = "rdw_" + to_string(c) + "_" + (choice.is_vam() ? "vam" : "am" + choice.label());
                files.add((base / (name + ".svg")).string(),
                          dextrous_map_svg(*map, c, choice, rdw->at(c, choice), figure_title(ctx, c, choice), {},
                                           axis_unit(ctx.mechanism.geometry())),
                          "--svg");
            }
        }
    }
    if (std::isfinite(table2_phi)) {
        // The valid workspace at Table 2's orientation under both thresholds, as the
        // planner draws it under a path.
        const ModeEvaluator evaluator(ctx.mechanism, ctx.index, ctx.options.thresholds);
        const std::string title = "Valid in at least one AM, \u03c6 = " + brief(rad_to_deg(table2_phi)) +
                                  "\u00b0, \u03ba_F\u207b\u00b9(" + to_string(ctx.index.index) + ", L = " +
                                  brief(evaluator.normalizing_length()) + ") > " +
                                  brief(ctx.options.thresholds.min_inv_kappa) + ", \u03c8 < " +
                                  brief(ctx.options.thresholds.max_psi_deg) + "\u00b0";
        const SvgMap svg = workspace_map_at(evaluator, table2_phi, ModeSet::all(), std::min(ctx.options.grid, 401), title);
        files.add((base / "workspace_phi.svg").string(), svg.str(), "--svg");
    }
}

/// The deflection maps' grid: at most this many nodes a side (a map is 9 pictures and a CSV).
constexpr int kDeflectionGrid = 201;

/// The finite values of one deflection map: how many, the smallest, the median, the largest.
struct DeflectionStats {
    long bounded = 0;
    double min = 0.0, median = 0.0, max = 0.0;
};

DeflectionStats deflection_stats(const std::vector<double>& values) {
    std::vector<double> finite;
    for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
    DeflectionStats s;
    s.bounded = static_cast<long>(finite.size());
    if (finite.empty()) return s;
    std::sort(finite.begin(), finite.end());
    s.min = finite.front();
    s.max = finite.back();
    s.median = finite[finite.size() / 2];
    return s;
}

std::string deflection_label(int k) { return k == 8 ? std::string("vam") : "am" + std::to_string(k + 1); }

/// The CSV of nine per-node maps (modes 1-8, then the VAM's) and the best mode at each
/// node, a row a grid node; `cell` writes a value (nothing where it does not exist).
std::string mode_maps_csv(const PositionGrid& grid, const std::array<std::vector<double>, 9>& maps,
                          const std::vector<int>& best, const std::function<void(std::string&, double)>& cell) {
    std::string csv = "x,y,am1,am2,am3,am4,am5,am6,am7,am8,vam,best_mode\n";
    for (int iy = 0; iy < grid.ny; ++iy) {
        for (int ix = 0; ix < grid.nx; ++ix) {
            const Vec2 p = grid.node(ix, iy);
            const std::size_t i = grid.index(ix, iy);
            csv += format_double(p.x()) + ',' + format_double(p.y());
            for (const std::vector<double>& m : maps) {
                csv += ',';
                cell(csv, m[i]);
            }
            csv += ',' + std::to_string(best[i]) + '\n';
        }
    }
    return csv;
}

/// The deflection maps (docs/elastostatics.md): one per mode and the VAM's, in mm, with
/// the same bands; and the CSV of their values (geometry units, empty where unbounded).
void add_deflection_files(const DeflectionMap& map, const ProcessDeflection& deflection, const std::string& dir,
                          const AxisUnit& axes, io::OutputFiles& files) {
    const double mm = 1e3 * deflection.model().length_unit();
    // The bands span about two decades from a tenth of the VAM's median: the best mode's
    // values sit in the middle, the others' larger ones in the top bands.
    const DeflectionStats vam = deflection_stats(map.translation[8]);
    const double lowest = vam.median > 0.0 ? 0.1 * vam.median * mm : 1e-3;
    const std::vector<double> edges = one_two_five_edges(lowest, 7);
    const Eigen::Vector3d& w = deflection.wrench();
    const std::string load = "(" + brief(w.x()) + ", " + brief(w.y()) + ", " + brief(w.z()) + ") N, N m";
    const std::filesystem::path base(dir);
    for (int k = 0; k < 9; ++k) {
        std::vector<double> values(map.translation[static_cast<std::size_t>(k)]);
        for (double& v : values) v *= mm;
        const std::string who = k == 8 ? std::string("VAM (best mode at each position)") : "AM " + std::to_string(k + 1);
        const std::string title = "Deflection |(\u03b4x, \u03b4y)| of P under " + load + ", \u03c6 = " +
                                  brief(rad_to_deg(map.phi)) + "\u00b0, " + who;
        files.add((base / ("deflection_" + deflection_label(k) + ".svg")).string(),
                  banded_map_svg(map.grid, values, edges, title, "mm", "unreachable or singular (unbounded)", false,
                                 axes),
                  "--svg");
    }
    const std::string csv = mode_maps_csv(map.grid, map.translation, map.best, [](std::string& out, double v) {
        if (std::isfinite(v)) out += format_double(v);
    });
    files.add((base / "deflection_phi.csv").string(), csv, "--svg");
}

/// The payload maps' grid: at most this many nodes a side.
constexpr int kPayloadGrid = 201;

/// The payload capacity maps (docs/dynamics.md, "Payload capacity"): one per mode and the
/// VAM's, in kg, with the same bands; and the CSV of their values (empty where the mode
/// is not valid, "inf" where the weight loads no actuator).
void add_payload_files(const PayloadMap& map, const std::string& dir, const AxisUnit& axes, io::OutputFiles& files) {
    // Bands: seven 1-2-5 edges from about a fiftieth of the VAM's largest capacity.
    double top = 0.0;
    for (double v : map.kg[8])
        if (std::isfinite(v) && v < std::numeric_limits<double>::max()) top = std::max(top, v);
    const std::vector<double> edges = one_two_five_edges(top > 0.0 ? top / 50.0 : 1e-3, 7);
    const std::filesystem::path base(dir);
    for (int k = 0; k < 9; ++k) {
        const std::string who = k == 8 ? std::string("VAM (best mode at each position)") : "AM " + std::to_string(k + 1);
        const std::string title = "Payload the motors hold at P, \u03c6 = " + brief(rad_to_deg(map.phi)) + "\u00b0, " + who;
        files.add((base / ("payload_" + deflection_label(k) + ".svg")).string(),
                  banded_map_svg(map.grid, map.kg[static_cast<std::size_t>(k)], edges, title, "kg",
                                 k == 8 ? "valid in no mode" : "not valid in this mode", true, axes),
                  "--svg");
    }
    const std::string csv = mode_maps_csv(map.grid, map.kg, map.best, [](std::string& out, double v) {
        if (v == std::numeric_limits<double>::max()) out += "inf";
        else if (std::isfinite(v)) out += format_double(v);
    });
    files.add((base / "payload_phi.csv").string(), csv, "--svg");
}

int run_workspace(const TableFlags& flags) {
    // Validate everything before computing or writing anything. The options are the
    // table's (requests/src/option_table.cpp), read by the request layer.
    const requests::OptionValues values = flags.values();
    WorkspaceArgs args;
    args.geometry_path = flags.given("geometry") ? flags.text_of("geometry") : std::string();
    args.scene_path = flags.given("scene") ? flags.text_of("scene") : std::string();
    args.table = values.text("table");
    args.phi_deg = values.real("phi_deg");
    args.grid = int_option(values, "grid");
    args.phi_step_deg = values.real("phi_step_deg");
    args.threads = int_option(values, "threads");
    args.svg_dir = values.text("svg");
    args.json_path = values.text("json");
    Context ctx{values.mechanism("geometry"), {}, {}, {}, {}};
    ctx.options.thresholds = read_thresholds(values);
    ctx.index = read_index_options(values);
    // docs/elastostatics.md: the deflection maps under --process-wrench, at Table 2's phi.
    const std::unique_ptr<ProcessDeflection> deflection =
        ProcessDeflection::from(values, "process_wrench", ctx.mechanism, args.geometry_path);
    // --index names the index whose normalising length --length sets; the other keeps its default.
    (ctx.index.index == ConditionIndex::J ? ctx.options.kappa_j_length : ctx.options.kappa_a_length) =
        ctx.index.normalizing_length;
    ctx.options.grid = args.grid;
    ctx.options.threads = args.threads;
    naming_flags({{"grid", "--grid"}, {"threads", "--threads"}, {"normalizing length", "--length"}},
                 [&] { ctx.options.validate(); });
    if (!std::isfinite(args.phi_deg)) throw_invalid("--phi", "must be a finite number, got " + format_double(args.phi_deg));
    ctx.sweep.step_deg = args.phi_step_deg;
    try {
        ctx.sweep.validate();
    } catch (const Error& e) {  // only the step is the user's: the range is Table 3's
        throw Error(e.kind(), "--phi-step", e.reason() + ", got " + format_double(args.phi_step_deg));
    }
    // Table 3 sweeps the orientations at every position, Table 2 one orientation.
    check_workspace_work(args.grid, (args.table != "2" ? ctx.sweep.samples_rad().size() : 0) + (args.table != "3" ? 1 : 0));
    for (WorkspaceCriterion c : kWorkspaceCriteria) {
        ctx.length[static_cast<int>(c)] = ctx.options.index_options(c).length(ctx.mechanism);
    }
    const std::shared_ptr<const Scene> scene = values.scene("scene");
    const bool want2 = args.table != "3", want3 = args.table != "2";
    if (!args.json_path.empty()) {
        // Fail before the long computation rather than after it.
        const std::filesystem::path parent = std::filesystem::path(args.json_path).parent_path();
        if (!parent.empty() && !std::filesystem::is_directory(parent)) {
            throw Error(Error::Kind::Io, args.json_path, "cannot be written: no folder " + parent.string());
        }
    }

    // The paper's numbers are shown only for the paper's model: its geometry (joint
    // limits none), thresholds and normalising lengths.
    ctx.paper = ctx.mechanism.geometry().to_json() == Geometry().to_json() &&
                ctx.options.thresholds.min_inv_kappa == Thresholds{}.min_inv_kappa &&
                ctx.options.thresholds.max_psi_deg == Thresholds{}.max_psi_deg && ctx.index.normalizing_length == 0.0;
    const std::string limits = json::parse(ctx.mechanism.geometry().to_json()).value("joint_limits", json::object()).dump();
    std::ostringstream out;
    out << "vam workspace: " << (args.geometry_path.empty() ? "the paper's geometry" : "geometry " + args.geometry_path)
        << ", drive model " << to_string(ctx.mechanism.geometry().drive) << ", working mode "
        << ctx.mechanism.geometry().working_mode.str() << ", joint limits "
        << (ctx.mechanism.geometry().joint_limits.empty() ? std::string("none") : limits + " (degrees, applied to every pose)")
        << ", thresholds kappa_F^-1 > " << brief(ctx.options.thresholds.min_inv_kappa) << ", psi < "
        << brief(ctx.options.thresholds.max_psi_deg) << " deg, each criterion alone plus reachability\n\n";
    std::unique_ptr<WorkspaceSlice> slice;
    if (want2) {
        const auto t0 = std::chrono::steady_clock::now();
        WorkspaceOptions o = ctx.options;
        if (static_cast<double>(args.grid) * args.grid > 2e6) o.progress = progress_printer("Table 2");
        slice = std::make_unique<WorkspaceSlice>(compute_workspace_slice(ctx.mechanism, deg_to_rad(args.phi_deg), o));
        report_table2(ctx, *slice, seconds_since(t0), out);
    }
    std::unique_ptr<DextrousMap> map;
    std::unique_ptr<RdwTable> rdw;
    if (want3) {
        const auto t0 = std::chrono::steady_clock::now();
        WorkspaceOptions o = ctx.options;
        o.progress = progress_printer("Table 3");
        map = std::make_unique<DextrousMap>(compute_dextrous_map(ctx.mechanism, ctx.sweep, o));
        rdw = std::make_unique<RdwTable>(regular_dextrous_workspace_table(*map, ctx.options.threads));
        report_table3(ctx, *map, *rdw, seconds_since(t0), out);
    }
    if (ctx.paper) {
        out << "Paper values: kappa column = the paper's kappa_F^-1(J) > 0.15 (shown beside both kappa indices), psi "
               "column = psi < 75 deg. The project's numbers are not tuned to them.\n";
    } else {
        out << "The paper's values are not shown: they belong to its mechanism, thresholds and lengths, not to this "
               "model.\n";
    }
    // docs/conventions.md section 7: the paper ignores feasibility, so the tables do too; the map at
    // Table 2's phi shows where the scene (and the joint limits) remove poses.
    std::unique_ptr<FeasibilityMap> removed;
    if (scene) {
        const ModeEvaluator with_scene(ctx.mechanism, ctx.index, ctx.options.thresholds, scene);
        removed = std::make_unique<FeasibilityMap>(feasibility_map_at(
            with_scene, deg_to_rad(args.phi_deg), std::min(ctx.options.grid, 401),
            // The file's name, not its path: a long path would not fit above the map.
            "Where the scene " + std::filesystem::path(args.scene_path).filename().string() +
                " removes poses, \u03c6 = " + brief(args.phi_deg) + "\u00b0"));
        const long before = removed->valid + removed->removed;
        out << "\nScene " << args.scene_path << " at phi = " << brief(args.phi_deg) << " deg: removes "
            << removed->removed << " of the " << before << " grid positions valid in some mode ("
            << fixed(before > 0 ? 100.0 * removed->removed / before : 0.0, 2)
            << " %); the tables above ignore the scene.\n";
    }
    std::unique_ptr<DeflectionMap> deflections;
    if (deflection) {
        deflections = std::make_unique<DeflectionMap>(
            deflection_map(*deflection, deg_to_rad(args.phi_deg), std::min(ctx.options.grid, kDeflectionGrid)));
        const Eigen::Vector3d& w = deflection->wrench();
        const double mm = 1e3 * deflection->model().length_unit();
        out << "\nDeflection |(dx, dy)| of P under the process wrench (" << brief(w.x()) << ", " << brief(w.y()) << ", "
            << brief(w.z()) << ") N, N m at phi = " << brief(args.phi_deg) << " deg, grid " << deflections->grid.nx
            << " x " << deflections->grid.ny << " (docs/elastostatics.md)\n"
            << "  AM     bounded at     min mm    median mm       max mm\n";
        for (int k = 0; k < 9; ++k) {
            const DeflectionStats st = deflection_stats(deflections->translation[static_cast<std::size_t>(k)]);
            out << "  " << pad(k == 8 ? std::string("VAM") : std::to_string(k + 1), 3, true) << pad(std::to_string(st.bounded), 13);
            if (st.bounded > 0) {
                out << pad(brief(st.min * mm), 11) << pad(brief(st.median * mm), 13) << pad(brief(st.max * mm), 13);
            }
            out << "\n";
        }
    }
    // docs/dynamics.md, "Payload capacity": with a torque limit and gravity, what the
    // motors can hold at Table 2's phi.
    std::unique_ptr<PayloadMap> payload;
    if (const auto capacity = PayloadCapacity::of(ctx.mechanism)) {
        const ModeEvaluator kinematic(without_torque_limit(ctx.mechanism), ctx.index, ctx.options.thresholds, scene);
        payload = std::make_unique<PayloadMap>(
            payload_map(*capacity, kinematic, deg_to_rad(args.phi_deg), std::min(ctx.options.grid, kPayloadGrid)));
        out << "\nPayload capacity at P (kg the motors hold statically within max_torque, besides the geometry's own "
               "masses and payload) at phi = "
            << brief(args.phi_deg) << " deg, grid " << payload->grid.nx << " x " << payload->grid.ny
            << " (docs/dynamics.md)\n  AM     valid at     min kg    median kg       max kg\n";
        for (int k = 0; k < 9; ++k) {
            std::vector<double> finite;
            for (double v : payload->kg[static_cast<std::size_t>(k)])
                if (std::isfinite(v)) finite.push_back(v);
            out << "  " << pad(k == 8 ? std::string("VAM") : std::to_string(k + 1), 3, true)
                << pad(std::to_string(finite.size()), 12);
            if (!finite.empty()) {
                std::sort(finite.begin(), finite.end());
                const auto show = [](double v) { return v == std::numeric_limits<double>::max() ? std::string("inf") : brief(v); };
                out << pad(show(finite.front()), 11) << pad(show(finite[finite.size() / 2]), 13) << pad(show(finite.back()), 13);
            }
            out << "\n";
        }
    }
    std::cout << out.str() << std::flush;
    if (!std::cout) throw Error(Error::Kind::Io, "stdout", "write failed");

    io::OutputFiles files;
    // Folders made for --svg, deepest first; removed (when empty) unless the outputs commit.
    std::vector<std::filesystem::path> created;
    struct RemoveCreated {
        std::vector<std::filesystem::path>* folders;
        ~RemoveCreated() {
            std::error_code ec;
            if (folders) for (const auto& f : *folders) std::filesystem::remove(f, ec);  // only an empty folder goes
        }
    } remove_created{&created};
    if (!args.svg_dir.empty()) {
        add_svgs(ctx, map.get(), rdw.get(), want2 ? deg_to_rad(args.phi_deg) : NAN, args.svg_dir, files, created);
        if (removed) files.add((std::filesystem::path(args.svg_dir) / "scene_phi.svg").string(), removed->svg.str(), "--svg");
        if (deflections)
            add_deflection_files(*deflections, *deflection, args.svg_dir, axis_unit(ctx.mechanism.geometry()), files);
        if (payload) add_payload_files(*payload, args.svg_dir, axis_unit(ctx.mechanism.geometry()), files);
    }
    if (!args.json_path.empty()) {
        io::WorkspaceRun run;
        run.options = ctx.options;
        run.sweep = ctx.sweep;
        run.phi_deg = args.phi_deg;
        run.drive = ctx.mechanism.geometry().drive;
        for (int c = 0; c < kWorkspaceCriterionCount; ++c) run.length[c] = ctx.length[c];
        json doc = io::workspace_document(run, slice.get(), rdw.get());
        if (removed) {
            doc["scene"] = {{"file", args.scene_path}, {"phi_deg", args.phi_deg},
                            {"valid_positions", removed->valid}, {"removed_positions", removed->removed}};
        }
        if (deflections) {
            const Eigen::Vector3d& w = deflection->wrench();
            json modes = json::object();
            for (int k = 0; k < 9; ++k) {
                const DeflectionStats st = deflection_stats(deflections->translation[static_cast<std::size_t>(k)]);
                json entry = {{"bounded_positions", st.bounded}};
                if (st.bounded > 0) {
                    entry["min"] = st.min;
                    entry["median"] = st.median;
                    entry["max"] = st.max;
                }
                modes[k == 8 ? std::string("VAM") : std::to_string(k + 1)] = entry;
            }
            std::array<long, 8> best{};
            for (int b : deflections->best)
                if (b > 0) ++best[static_cast<std::size_t>(b - 1)];
            modes["VAM"]["best_mode_positions"] = best;
            doc["deflection"] = {{"wrench", {w.x(), w.y(), w.z()}},
                                 {"phi_deg", args.phi_deg},
                                 {"grid", {{"nx", deflections->grid.nx}, {"ny", deflections->grid.ny},
                                           {"step", deflections->grid.step}}},
                                 {"positions", static_cast<long>(deflections->grid.size())},
                                 {"unit", "geometry length units: |(dx, dy)| of P"},
                                 {"modes", modes}};
        }
        if (payload) {
            // docs/dynamics.md, "Payload capacity": kg per mode over the positions where it is valid.
            json modes = json::object();
            for (int k = 0; k < 9; ++k) {
                std::vector<double> finite;
                for (double v : payload->kg[static_cast<std::size_t>(k)])
                    if (std::isfinite(v) && v < std::numeric_limits<double>::max()) finite.push_back(v);
                json entry = {{"valid_positions", static_cast<long>(finite.size())}};
                if (!finite.empty()) {
                    std::sort(finite.begin(), finite.end());
                    entry["min"] = finite.front();
                    entry["median"] = finite[finite.size() / 2];
                    entry["max"] = finite.back();
                }
                modes[k == 8 ? std::string("VAM") : std::to_string(k + 1)] = entry;
            }
            doc["payload_capacity"] = {{"phi_deg", args.phi_deg},
                                       {"grid", {{"nx", payload->grid.nx}, {"ny", payload->grid.ny},
                                                 {"step", payload->grid.step}}},
                                       {"unit", "kg at P, held statically within max_torque"},
                                       {"modes", modes}};
        }
        files.add(args.json_path, doc.dump(2) + "\n", "--json");
    }
    files.commit();
    remove_created.folders = nullptr;
    return 0;
}

}  // namespace

void add_workspace_command(CLI::App& app, Job& job) {
    add_table_command(app, "workspace", "workspace",
                      "The paper's Tables 2 and 3 beside the project's numbers, and the maps of its Figures 3 and 4 "
                      "as SVG",
                      job, run_workspace);
}

}  // namespace vam::cli
