#include "cli.hpp"
#include "cli_output.hpp"

#include <cstdio>

#include "vam/base/error.hpp"

namespace vam::cli {

void add_model_options(CLI::App& command, CommonOptions& options) {
    command.add_option("--geometry", options.geometry_path, "Geometry file (JSON, docs/conventions.md section 1)");
    command.add_option("--min-inv-kappa", options.min_inv_kappa, "Validity needs kappa_F^-1 above this")
        ->capture_default_str();
    command.add_option("--max-psi", options.max_psi_deg, "Validity needs psi below this (degrees)")
        ->capture_default_str();
}

void add_index_options(CLI::App& command, CommonOptions& options) {
    command.add_option("--index", options.index,
                       "Condition index: J (kinematic Jacobian, the paper's) or A (direct Jacobian)")
        ->capture_default_str();
    command.add_option("--length", options.length,
                       "Normalising length of the index (default: rho for J, 8 for A)");
}

Mechanism load_mechanism(const CommonOptions& options) {
    if (options.geometry_path.empty()) return Mechanism{};
    // read_file rather than Geometry::load: it tells a directory or an endless device
    // from a malformed file (I/O, status 1, rather than invalid input).
    return Mechanism{Geometry::from_json(read_file(options.geometry_path), options.geometry_path)};
}

void add_scene_option(CLI::App& command, CommonOptions& options) {
    command.add_option("--scene", options.scene_path,
                       "Scene file (JSON, docs/conventions.md section 7): obstacles, link and platform widths, clearance");
}

std::shared_ptr<const Scene> load_scene(const CommonOptions& options) {
    if (options.scene_path.empty()) return nullptr;
    return std::make_shared<const Scene>(Scene::from_json(read_file(options.scene_path), options.scene_path));
}

Thresholds load_thresholds(const CommonOptions& options) {
    Thresholds t;
    t.min_inv_kappa = options.min_inv_kappa;
    t.max_psi_deg = options.max_psi_deg;
    try {
        t.validate();
    } catch (const Error& e) {  // name the flag the user typed, not the library field
        throw Error(e.kind(), e.field() == "min_inv_kappa" ? "--min-inv-kappa" : "--max-psi",
                    e.reason() + ", got " + format_double(e.field() == "min_inv_kappa" ? t.min_inv_kappa : t.max_psi_deg));
    }
    warn_unusual_thresholds(t.min_inv_kappa, t.max_psi_deg);
    return t;
}

IndexOptions load_index_options(const CommonOptions& options) {
    IndexOptions o;
    try {
        o.index = parse_condition_index(options.index);
    } catch (const Error& e) {
        throw Error(e.kind(), "--index", e.reason());
    }
    o.normalizing_length = options.length;
    try {
        o.validate();
    } catch (const Error& e) {
        throw Error(e.kind(), "--length", e.reason() + ", got " + format_double(options.length));
    }
    return o;
}


}  // namespace vam::cli
