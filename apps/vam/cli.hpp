#pragma once
// Shared pieces of the vam program: common options, loading the model, output.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "vam/io/number_format.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/base/input_file.hpp"
#include "vam/collision/scene.hpp"

namespace vam::cli {

/// Options every subcommand shares.
struct CommonOptions {
    std::string geometry_path;
    double min_inv_kappa = 0.15;
    double max_psi_deg = 75.0;
    std::string index = "J";
    double length = 0.0;  // 0: the index's default
    std::string scene_path;  // empty: no scene
};

/// --geometry, --min-inv-kappa, --max-psi.
void add_model_options(CLI::App& command, CommonOptions& options);
/// --index J|A, --length L.
void add_index_options(CLI::App& command, CommonOptions& options);

/// --scene FILE (docs/conventions.md section 7).
void add_scene_option(CLI::App& command, CommonOptions& options);

/// The scene of --scene, or null without one; throws vam::Error.
std::shared_ptr<const Scene> load_scene(const CommonOptions& options);

/// Builds the validated model from the options; throws vam::Error.
Mechanism load_mechanism(const CommonOptions& options);
Thresholds load_thresholds(const CommonOptions& options);
IndexOptions load_index_options(const CommonOptions& options);

using io::format_double;

/// Reads a whole input file (or stdin for "-"), bounded: vam::read_input_file.
inline std::string read_file(const std::string& path) { return read_input_file(path); }

/// A subcommand's work, run after parsing; returns the exit status.
using Job = std::function<int()>;

}  // namespace vam::cli
