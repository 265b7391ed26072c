#pragma once
// The committed query set of vam-bench (benchmarks/queries/): start / goal pairs
// labelled by what a path between them needs, and their lattice optima.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/pose.hpp"

namespace vam::bench {

/// needs_switch: no mode is valid at both ends (and one switch suffices).
/// single_mode_but_switch_helps: a mode is valid at both ends, but the lattice optimum
/// switches (LatticeOptimum::min_switches says whether one mode alone can do it).
/// single_mode: the lattice optimum keeps one mode. multi_switch: every path needs two
/// or more switches (the lattice with a prohibitive switch cost still switches twice).
/// Scene queries (scene_queries.csv) have the class "scene_<name>": a query over the
/// committed scene examples/scenes/<name>.json whose straight motion collides.
inline const std::vector<std::string>& query_classes() {
    static const std::vector<std::string> c{"needs_switch", "single_mode_but_switch_helps", "single_mode",
                                            "multi_switch", "scene_pegs", "scene_wall_gap"};
    return c;
}

struct Query {
    std::string id, cls;
    Pose start, goal;  // phi in radians
    ModeSet start_modes, goal_modes;  // valid under the planning thresholds (and the scene)
    std::string scene;                // name of a committed scene; empty: none
    std::string scene_path;           // the scene file, resolved by the reader of the query set
};

/// The lattice baseline of a query (lattice_optima.csv).
struct LatticeOptimum {
    double cost = 0.0, length = 0.0;  // optimum on the lattice
    int switches = 0;
    double simplified_cost = 0.0;     // after the planner's simplifier: a tighter bound
    int min_switches = 0;             // fewest switches any lattice path needs
};

inline std::string mode_list(ModeSet s) {
    std::string out;
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!s.contains(m)) continue;
        if (!out.empty()) out += ' ';
        out += std::to_string(m.number());
    }
    return out;
}

inline ModeSet parse_mode_list(const std::string& text) {
    std::istringstream in(text);
    ModeSet s;
    int n;
    while (in >> n) s.insert(ActuatingMode::from_number(n));
    return s;
}

inline std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) out.push_back(field);
    return out;
}

inline std::string fmt(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

constexpr const char* kQueryHeader = "id,class,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg,start_modes,goal_modes";
constexpr const char* kSceneQueryHeader =
    "id,class,scene,start_x,start_y,start_phi_deg,goal_x,goal_y,goal_phi_deg,start_modes,goal_modes";

/// The file of a committed scene named in a query set at `queries_path`: the source
/// tree keeps the scenes in examples/scenes/, an installed copy in share/vam/scenes/.
inline std::string scene_file(const std::string& queries_path, const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(queries_path).parent_path();
    for (const auto& candidate : {dir / ".." / ".." / "examples" / "scenes", dir / ".." / "scenes"}) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(candidate / (name + ".json"), ec)) {
            return (candidate / (name + ".json")).lexically_normal().string();
        }
    }
    throw std::runtime_error(queries_path + ": scene \"" + name + "\" not found beside it (examples/scenes/" + name +
                             ".json)");
}

/// Reads queries.csv or scene_queries.csv (the same columns and a scene after the class).
inline std::vector<Query> read_queries(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    std::string line;
    std::getline(in, line);
    const bool scenes = line == kSceneQueryHeader;
    if (!scenes && line != kQueryHeader) throw std::runtime_error(path + ": unexpected header");
    std::vector<Query> out;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        auto f = split_csv(line);
        if (f.size() != (scenes ? 11u : 10u)) throw std::runtime_error(path + ": malformed row: " + line);
        Query q;
        if (scenes) {
            q.scene = f[2];
            q.scene_path = scene_file(path, q.scene);
            f.erase(f.begin() + 2);
        }
        q.id = f[0];
        q.cls = f[1];
        q.start = {std::stod(f[2]), std::stod(f[3]), deg_to_rad(std::stod(f[4]))};
        q.goal = {std::stod(f[5]), std::stod(f[6]), deg_to_rad(std::stod(f[7]))};
        q.start_modes = parse_mode_list(f[8]);
        q.goal_modes = parse_mode_list(f[9]);
        out.push_back(q);
    }
    return out;
}

constexpr const char* kOptimaHeader =
    "id,xy_resolution,phi_resolution_deg,connect_radius,switch_cost,cost,length,switches,simplified_cost,"
    "min_switches";

inline std::map<std::string, LatticeOptimum> read_optima(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot be read");
    std::string line;
    std::getline(in, line);
    if (line != kOptimaHeader) throw std::runtime_error(path + ": unexpected header");
    std::map<std::string, LatticeOptimum> out;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto f = split_csv(line);
        if (f.size() != 10) throw std::runtime_error(path + ": malformed row: " + line);
        out[f[0]] = {std::stod(f[5]), std::stod(f[6]), std::stoi(f[7]), std::stod(f[8]), std::stoi(f[9])};
    }
    return out;
}

}  // namespace vam::bench
