// vam-roadmap-load-bench: what loading a prepared roadmap file costs (docs/planner.md,
// "Loading"), on files generated at benchmark time from fixed settings:
//   build --samples N --seed S --out FILE   a roadmap of the default settings (the workload)
//   forge --poses N --out FILE              N equal poses and no edges, with a right checksum
//   load FILE [--loads K] [--query]         loads FILE K times (median time), then plans one
//                                           query on it when asked
// Each command prints one JSON object on stdout. A load's memory is the process's peak
// RSS (getrusage) less its peak before the first load (after a small roadmap was loaded,
// so that the code is paged in): run each load in a process of its own
// (benchmarks/roadmap_load.sh does, for the committed workload).

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "clock.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace {

using namespace vam;
using bench::Clock;
using bench::peak_rss_kb;
using bench::since;
using bench::thread_cpu_s;

std::uint64_t get_u64(const std::string& s, std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<unsigned char>(s[at + i])) << (8 * i);
    return v;
}
void put_u64(std::string& s, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

/// The file of docs/planner.md with `poses` copies of a built roadmap's first pose and
/// no edges (header: sizes at bytes 12, 20, 28, 36; 116 bytes; the checksum last).
std::string forged(std::size_t poses) {
    planner::RoadmapBuildOptions o;
    o.samples = 400;
    const std::string bytes = planner::PreparedRoadmap::build(PlanningSettings{}, o).to_bytes();
    const std::size_t header = 116, fingerprint = get_u64(bytes, 12) + get_u64(bytes, 20), pose_bytes = 25;
    std::string out = bytes.substr(0, header + fingerprint);
    put_u64(out, 28, poses);
    put_u64(out, 36, 0);
    const std::string pose = bytes.substr(header + fingerprint, pose_bytes);
    out.reserve(out.size() + poses * pose_bytes + 8);
    for (std::size_t i = 0; i < poses; ++i) out += pose;
    const std::uint64_t h = planner::roadmap_checksum(out.data(), out.size());
    out.append(8, '\0');
    put_u64(out, out.size() - 8, h);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vam-roadmap-load-bench: the time and memory of loading a prepared roadmap file"};
    app.require_subcommand(1);
    std::string out, file;
    std::size_t samples = 680000, poses = 5000;
    std::uint32_t seed = 1;
    int loads = 3;
    bool query = false;
    CLI::App* build = app.add_subcommand("build", "build the workload roadmap (default settings) and write it");
    build->add_option("--samples", samples, "poses drawn")->check(CLI::PositiveNumber);
    build->add_option("--seed", seed, "seed of the poses")->check(CLI::PositiveNumber);
    build->add_option("--out", out, "roadmap file")->required();
    CLI::App* forge = app.add_subcommand("forge", "write a file of equal poses and no edges with a right checksum");
    forge->add_option("--poses", poses, "poses")->check(CLI::PositiveNumber);
    forge->add_option("--out", out, "roadmap file")->required();
    CLI::App* load = app.add_subcommand("load", "load a file (the median of --loads), then optionally plan one query");
    load->add_option("file", file, "roadmap file")->required();
    load->add_option("--loads", loads, "loads timed")->check(CLI::PositiveNumber);
    load->add_flag("--query", query, "plan one query on the loaded roadmap");
    CLI11_PARSE(app, argc, argv);

    nlohmann::json j;
    try {
        if (*build) {
            planner::RoadmapBuildOptions o;
            o.samples = samples;
            o.seed = seed;
            const Clock::time_point t0 = Clock::now();
            const planner::PreparedRoadmap r = planner::PreparedRoadmap::build(PlanningSettings{}, o);
            const double build_s = since(t0);
            io::write_file_atomically(out, r.to_bytes());
            const planner::RoadmapStats& s = r.stats();
            j = {{"command", "build"}, {"samples", s.samples}, {"seed", seed}, {"poses", s.poses}, {"nodes", s.nodes},
                 {"motion_edges", s.motion_edges}, {"build_s", build_s}, {"memory_estimate_mb", s.memory_mb},
                 {"memory_limited", s.memory_limited}, {"peak_rss_kb", peak_rss_kb()},
                 {"file_bytes", std::filesystem::file_size(out)}};
        } else if (*forge) {
            io::write_file_atomically(out, forged(poses));
            j = {{"command", "forge"}, {"poses", poses}, {"file_bytes", std::filesystem::file_size(out)}};
        } else {
            // A small roadmap loaded first, so that the code a load runs is paged in
            // before the peak is read: what is left is the roadmap's own memory.
            planner::PreparedRoadmap::from_bytes(forged(50), "warm-up");
            const long before = peak_rss_kb();
            std::vector<double> wall, cpu;
            std::optional<planner::PreparedRoadmap> r;
            for (int i = 0; i < loads; ++i) {
                r.reset();
                const Clock::time_point t0 = Clock::now();
                const double c0 = thread_cpu_s();
                r.emplace(planner::PreparedRoadmap::load(file));
                cpu.push_back(thread_cpu_s() - c0);
                wall.push_back(since(t0));
            }
            const long after = peak_rss_kb();
            std::sort(wall.begin(), wall.end());
            std::sort(cpu.begin(), cpu.end());
            const std::uint64_t bytes = std::filesystem::file_size(file);
            j = {{"command", "load"},
                 {"file", file},
                 {"file_bytes", bytes},
                 {"poses", r->stats().poses},
                 {"nodes", r->stats().nodes},
                 {"loads", loads},
                 {"load_s", wall[wall.size() / 2]},
                 {"load_cpu_s", cpu[cpu.size() / 2]},
                 {"peak_rss_before_kb", before},
                 {"peak_rss_kb", after},
                 {"load_rss_over_file", static_cast<double>(after - before) * 1024.0 / static_cast<double>(bytes)}};
            if (query) {
                planner::PlanQuery q;
                q.start = {4.2, 0.25, deg_to_rad(10.0)};
                q.goal = {7.65, 3.6, deg_to_rad(10.0)};
                const Clock::time_point t0 = Clock::now();
                const PlanResult p = r->plan(q);
                j["query_s"] = since(t0);
                j["query_solved"] = p.status == PlanStatus::Solved;
                j["query_cost"] = p.cost;
                j["peak_rss_after_query_kb"] = peak_rss_kb();
            }
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "vam-roadmap-load-bench: %s\n", e.what());
        return 1;
    }
    std::printf("%s\n", j.dump().c_str());
    return 0;
}
