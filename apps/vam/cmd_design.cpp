// vam design: the geometry whose VAM has the largest regular dextrous workspace
// (docs/conventions.md section 10). Writes the best geometry, a JSON report, the convergence and the best
// design's RDW map as SVG (beside the report: <report>-convergence.svg, <report>-rdw.svg).

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_output.hpp"
#include "commands.hpp"
#include "flag_names.hpp"
#include "table_flags.hpp"
#include "vam/design/search.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"
#include "vam/render/workspace_svg.hpp"

namespace vam::cli {
namespace {

using nlohmann::json;
using namespace vam::design;

struct DesignArgs {
    std::string design_path, criterion, out_path, report_path;
    std::uint32_t seed = 1;
    int budget = SearchSettings{}.budget;
    int threads = 2;
    int global_grid = SearchSettings{}.global_grid;
    int local_grid = SearchSettings{}.local_grid;
};

/// The flags, read through the request layer (the table's bounds, decimal digits only).
DesignArgs design_args(const TableFlags& f) {
    const requests::OptionValues v = f.values({"design", "out", "report"});
    DesignArgs a;
    a.design_path = f.text_of("design");
    a.criterion = v.text("criterion");
    a.out_path = f.text_of("out");
    a.report_path = f.text_of("report");
    if (a.out_path.empty()) throw_invalid("--out", "is required: the best geometry's file");
    if (a.report_path.empty()) throw_invalid("--report", "is required: the report's file");
    a.seed = static_cast<std::uint32_t>(v.integer("seed"));
    a.budget = int_option(v, "budget");
    a.threads = int_option(v, "threads");
    a.global_grid = int_option(v, "global_grid");
    a.local_grid = int_option(v, "local_grid");
    return a;
}

json variables_json(const DesignPoint& p) {
    return {{"proximal_length", p[kProximalLength]},
            {"distal_length", p[kLegLengthSum] - p[kProximalLength]},
            {"leg_length_sum", p[kLegLengthSum]},
            {"platform_radius", p[kPlatformRadius]}};
}

json disc_json(const Disc& d) { return {{"center", {d.centre.x(), d.centre.y()}}, {"radius", d.radius}}; }

json report_json(const DesignReport& r) {
    json table3;
    for (int n = 1; n <= 8; ++n) table3[std::to_string(n)] = r.rdw.modes[n - 1].radius;
    table3["VAM"] = r.rdw.vam.radius;
    return {{"variables", variables_json(r.point)}, {"rdw", disc_json(r.rdw.vam)}, {"table3", table3}};
}

/// Four significant digits, for the picture's labels.
std::string four_digits(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

constexpr std::array<std::pair<const char*, const char*>, 4> kStageColours{
    {{"global", "#1f77b4"}, {"local", "#ff7f0e"}, {"refine", "#2ca02c"}, {"polish", "#9467bd"}}};

const char* stage_colour(const std::string& stage) {
    for (const auto& [name, colour] : kStageColours) {
        if (stage == name) return colour;
    }
    return "black";
}

// Each evaluation's radius (dots, by stage) and the best so far (line) against the
// evaluation count.
std::string convergence_svg(const SearchResult& r) {
    const double w = 680, h = 340, left = 60, right = 20, top = 40, bottom = 70;
    double top_radius = 0.0;
    for (const Evaluation& e : r.evaluations) top_radius = std::max(top_radius, e.radius);
    // Round ticks: a step of 1, 2 or 5 times a power of ten, about four of them, and the
    // axis up to the first tick above every radius.
    const double raw_step = std::max(top_radius, 1e-9) / 4.0;
    const double power = std::pow(10.0, std::floor(std::log10(raw_step)));
    const double tick = raw_step <= power ? power : raw_step <= 2 * power ? 2 * power : raw_step <= 5 * power ? 5 * power : 10 * power;
    const int ticks = std::max(1, static_cast<int>(std::ceil(top_radius / tick - 1e-9)));
    top_radius = tick * ticks;
    const std::size_t n = std::max<std::size_t>(r.evaluations.size(), 2);
    const auto px = [&](double i) { return left + (w - left - right) * i / double(n - 1); };
    const auto py = [&](double v) { return top + (h - top - bottom) * (1.0 - v / top_radius); };
    const auto text = [](double x, double y, const std::string& anchor, const std::string& body) {
        std::ostringstream t;
        t << "<text x=\"" << x << "\" y=\"" << y << "\" text-anchor=\"" << anchor << "\">" << body << "</text>\n";
        return t.str();
    };
    const auto segment = [](double x1, double y1, double x2, double y2) {
        std::ostringstream t;
        t << "<line x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2 << "\" y2=\"" << y2 << "\" stroke=\"black\"/>\n";
        return t.str();
    };
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << text(left, 20, "start",
              "vam design: VAM RDW radius per evaluation (" + r.global_algorithm + ", then " + r.local_algorithm + ")")
      << segment(left, h - bottom, w - right, h - bottom) << segment(left, top, left, h - bottom)
      << text(w / 2, h - bottom + 30, "middle", "evaluation")
      << text(left, h - bottom + 15, "middle", "1") << text(w - right, h - bottom + 15, "middle", std::to_string(n));
    for (int k = 0; k <= ticks; ++k) {
        s << segment(left - 4, py(tick * k), left, py(tick * k)) << text(left - 6, py(tick * k) + 4, "end", four_digits(tick * k));
    }
    s << "<text x=\"16\" y=\"" << (top + h - bottom) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
      << (top + h - bottom) / 2 << ")\">VAM RDW radius (" << axis_unit(r.best.geometry).name << ")</text>\n";
    std::string line;
    double best = 0.0;
    for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
        const Evaluation& e = r.evaluations[i];
        best = std::max(best, e.radius);
        s << "<circle cx=\"" << px(double(i)) << "\" cy=\"" << py(e.radius) << "\" r=\"2\" fill=\""
          << stage_colour(e.stage) << "\"/>\n";
        line += (i ? " " : "") + std::to_string(px(double(i))) + "," + std::to_string(py(best));
    }
    s << "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"" << line << "\"/>\n<text x=\""
      << left << "\" y=\"" << h - 12 << "\">radius of each evaluation on its stage's grid: ";
    for (const auto& [name, colour] : kStageColours) s << "<tspan fill=\"" << colour << "\">" << name << "</tspan> ";
    s << "<tspan fill=\"#d62728\">best so far</tspan></text>\n</svg>\n";
    return s.str();
}

std::string rdw_svg(const DesignReport& r, const DesignProblem& problem) {
    const RdwResult& w = r.rdw;
    std::vector<std::uint8_t> shade(w.grid.size());
    for (std::size_t i = 0; i < shade.size(); ++i) shade[i] = !w.sweepable[i] ? 0 : w.good[i] ? 2 : 1;
    const MapPalette palette;
    SvgMap map(w.grid.bounds(), "Best design: VAM RDW radius " + four_digits(w.vam.radius) + ", criterion " +
                                    to_string(problem.criterion) + ", l1 = " + four_digits(r.point[kProximalLength]) +
                                    ", l2 = " + four_digits(r.point[kLegLengthSum] - r.point[kProximalLength]) +
                                    ", r_p = " + four_digits(r.point[kPlatformRadius]));
    map.set_axis_unit(axis_unit(r.geometry));
    map.add_cells(w.grid, shade, {palette.dark, palette.mid, palette.light});
    if (w.vam.found) map.add_circle(w.vam.centre, w.vam.radius, palette.circle);
    for (int i = 0; i < 3; ++i) map.add_point(r.geometry.base_points[i], "black", "A" + std::to_string(i + 1));
    map.add_legend(palette.dark, "\u03c6 cannot sweep the range");
    map.add_legend(palette.mid, "criterion fails at some phi in every mode");
    map.add_legend(palette.light, "good (VAM)");
    map.add_legend(palette.circle, "RDW", true);
    return map.str();
}

std::string svg_path(const std::string& report, const std::string& suffix) {
    std::filesystem::path p(report);
    p.replace_extension();
    return p.string() + suffix;
}

void require_folder(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
        throw Error(Error::Kind::Io, path, "cannot be written: no folder " + parent.string());
    }
}

// The summary line: how the search ended, the best design and its radius at the final
// resolution (and why it differs from the progress's, which are on coarser grids), the
// default geometry's, and every file written.
std::string design_summary(const SearchResult& r, double seconds, const std::vector<std::string>& written) {
    std::ostringstream s;
    const std::string early = r.early_stop();
    s << "vam design: " << r.evaluations.size() << " of " << r.budget << " evaluations in " << four_digits(seconds) << " s";
    if (!early.empty()) s << " (stopped early: " << early << ")";
    s << "; best l1 = " << format_double(r.best.point[kProximalLength])
      << ", l2 = " << format_double(r.best.point[kLegLengthSum] - r.best.point[kProximalLength])
      << ", r_p = " << format_double(r.best.point[kPlatformRadius]) << ": VAM RDW radius "
      << four_digits(r.best.rdw.vam.radius) << " at (" << four_digits(r.best.rdw.vam.centre.x()) << ", "
      << four_digits(r.best.rdw.vam.centre.y()) << ") on the final grid (step " << four_digits(r.grid_step) << ")";
    if (!r.stages.empty()) {
        const StageReport* found = nullptr;
        for (const StageReport& st : r.stages) {
            if (st.evaluations > 0) found = &st;
        }
        const double best_seen = r.evaluations.empty() ? 0.0 : r.evaluations.back().best_overall;
        if (found != nullptr && four_digits(r.search_radius) != four_digits(r.best.rdw.vam.radius)) {
            s << ", re-evaluated from " << four_digits(r.search_radius) << " on the " << found->name << " stage's grid "
              << found->grid;
        }
        if (four_digits(best_seen) != four_digits(r.search_radius)) {
            s << " (the progress's best, " << four_digits(best_seen) << ", is the largest radius on any stage's grid)";
        }
    }
    s << "; default geometry under the same limits " << four_digits(r.paper.rdw.vam.radius) << "; wrote "
      << file_list(written);
    return s.str();
}

int run_design(const DesignArgs& args) {
    // Validate everything before the search, and write nothing before it succeeds.
    DesignProblem problem = args.design_path.empty() ? DesignProblem{} : DesignProblem::load(args.design_path);
    if (!args.criterion.empty())
        naming_flags({{"criterion", "--criterion"}}, [&] { problem.criterion = parse_criterion(args.criterion); });
    problem.validate();
    SearchSettings settings;
    settings.seed = args.seed;
    settings.budget = args.budget;
    settings.threads = args.threads;
    settings.global_grid = args.global_grid;
    settings.local_grid = args.local_grid;
    naming_flags({{"budget", "--budget"}, {"threads", "--threads"}, {"global_grid", "--global-grid"},
                  {"local_grid", "--local-grid"}},
                 [&] { settings.validate(); });
    io::OutputFiles::require_distinct({{args.out_path, "--out"}, {args.report_path, "--report"},
                                       {svg_path(args.report_path, "-convergence.svg"), "--report's convergence plot"},
                                       {svg_path(args.report_path, "-rdw.svg"), "--report's RDW map"}});
    require_folder(args.out_path);
    require_folder(args.report_path);
    // Progress: the best radius of every evaluation so far (never decreasing; each stage's
    // radii are on its own grid), and a line as each stage ends, saying why.
    settings.progress = [&](int evaluations, const Evaluation& e) {
        if (!quiet() && (evaluations % 10 == 0 || evaluations == settings.budget)) {
            std::cerr << "vam design: " << evaluations << "/" << settings.budget << " evaluations (" << e.stage
                      << " stage, grid " << e.grid << "), best radius so far " << four_digits(e.best_overall) << "\n";
        }
    };
    settings.stage_end = [&](const StageReport& stage) {
        if (quiet()) return;
        std::cerr << "vam design: " << stage.name << " stage (grid " << stage.grid << ") ";
        if (stage.evaluations == 0) {
            std::cerr << vam::design::describe(stage.stop) << "\n";
        } else {
            std::cerr << stage.evaluations << " of " << stage.allotted << " evaluations, " << vam::design::describe(stage.stop)
                      << "; its best radius " << four_digits(stage.best_radius) << "\n";
        }
    };
    const auto t0 = std::chrono::steady_clock::now();
    // The final grid is sized on the best design's box, known only after the search; a
    // final_step too fine for it is the design file's key, named as the file has it.
    const SearchResult r = [&] {
        try {
            return search(problem, settings);
        } catch (const Error& e) {
            if (e.field() != "final_step" || args.design_path.empty()) throw;
            throw Error(e.kind(), args.design_path + ".final_step", e.reason());
        }
    }();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    json report;
    report["best"] = report_json(r.best);
    report["default"] = report_json(r.paper);
    json bounds;
    for (const Variable& v : problem.variables) bounds[v.name] = {v.lo, v.hi};
    const json limits = json::parse(r.best.geometry.to_json()).value("joint_limits", json::object());
    report["settings"] = {{"criterion", to_string(problem.criterion)},
                          {"grid_step", r.grid_step},
                          {"phi_range_deg", {problem.sweep.lo_deg, problem.sweep.hi_deg}},
                          {"phi_step_deg", problem.sweep.step_deg},
                          {"thresholds", {{"min_inv_kappa", problem.thresholds.min_inv_kappa},
                                          {"max_psi_deg", problem.thresholds.max_psi_deg}}},
                          {"joint_limits", limits},
                          {"bounds", bounds},
                          {"seed", settings.seed},
                          {"budget", settings.budget},
                          {"global", {{"algorithm", r.global_algorithm}, {"grid", settings.global_grid}}},
                          {"local", {{"algorithm", r.local_algorithm}, {"grid", settings.local_grid},
                                     {"refine_grids", {2 * (settings.local_grid - 1) + 1, 4 * (settings.local_grid - 1) + 1}}}},
                          {"normalizing_length", "rho of the design's platform"}};
    json log = json::array(), best_after = json::array();
    double best = 0.0;
    for (const Evaluation& e : r.evaluations) {
        best = std::max(best, e.radius);
        best_after.push_back(best);
        log.push_back({{"stage", e.stage}, {"grid", e.grid}, {"variables", variables_json(e.point)}, {"radius", e.radius}});
    }
    json stages = json::array();
    for (const StageReport& st : r.stages) {
        stages.push_back({{"stage", st.name}, {"grid", st.grid}, {"allotted", st.allotted}, {"evaluations", st.evaluations},
                          {"best_radius", st.best_radius}, {"stop", to_string(st.stop)}});
    }
    report["evaluations"] = {{"count", r.evaluations.size()}, {"best_radius", best_after}, {"log", log},
                             {"stages", stages}, {"early_stop", r.early_stop()},
                             {"search_radius", r.search_radius}};
    report["seconds"] = seconds;

    const std::vector<std::string> written{args.out_path, args.report_path, svg_path(args.report_path, "-convergence.svg"),
                                           svg_path(args.report_path, "-rdw.svg")};
    io::OutputFiles files;
    files.add(written[0], r.best.geometry.to_json() + "\n", "--out");
    files.add(written[1], report.dump(2) + "\n", "--report");
    files.add(written[2], convergence_svg(r), "--report's convergence plot");
    files.add(written[3], rdw_svg(r.best, problem), "--report's RDW map");
    files.commit();
    summary(design_summary(r, seconds, written));
    return 0;
}

}  // namespace

void add_design_command(CLI::App& app, Job& job) {
    add_table_command(app, "design", "design",
                      "Search the geometry whose VAM has the largest regular dextrous workspace (docs/design.md)", job,
                      [](const TableFlags& flags) { return run_design(design_args(flags)); });
}

}  // namespace vam::cli
