// PreparedRoadmap::repaired against an independent expectation: the roadmap built for one
// scene, each stored pose and motion checked again from scratch in the other scene by the
// build's own checks (ModeEvaluator::valid_modes, motion_valid_modes), what fails
// removed. The repair must keep exactly that, whatever shortcut it takes. The stored
// poses and edges are read from the file format of docs/planner.md, not through the
// roadmap's internals.

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "committed_scenes.hpp"
#include "vam/collision/scene.hpp"
#include "vam/path/motion_check.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace test_roadmap_repair {

using namespace vam;
using namespace vam::planner;

namespace {

struct Stored {
    std::vector<Pose> poses;
    std::vector<std::uint8_t> modes;
    struct Edge {
        std::uint32_t a, b;
        std::uint8_t modes;
        bool operator==(const Edge& o) const { return a == o.a && b == o.b && modes == o.modes; }
    };
    std::vector<Edge> edges;
};

template <typename T>
T read(const std::string& bytes, std::size_t& at) {
    REQUIRE(at + sizeof(T) <= bytes.size());
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));  // little-endian, as the machines this runs on
    at += sizeof(T);
    return v;
}

/// The poses, their mode sets and the motion edges of a roadmap file (docs/planner.md).
Stored stored(const PreparedRoadmap& roadmap) {
    const std::string bytes = roadmap.to_bytes();
    std::size_t at = 8 + 4;  // magic, version
    const auto geometry = read<std::uint64_t>(bytes, at);
    const auto scene = read<std::uint64_t>(bytes, at);
    const auto poses = read<std::uint64_t>(bytes, at);
    const auto edges = read<std::uint64_t>(bytes, at);
    at += 8 * 6 + 4 * 4 + 8 + geometry + scene;  // thresholds, ids, samples, fingerprint
    Stored s;
    for (std::uint64_t i = 0; i < poses; ++i) {
        Pose p;
        p.x = read<double>(bytes, at);
        p.y = read<double>(bytes, at);
        p.phi = read<double>(bytes, at);
        s.poses.push_back(p);
        s.modes.push_back(read<std::uint8_t>(bytes, at));
    }
    for (std::uint64_t i = 0; i < edges; ++i) {
        Stored::Edge e{};
        e.a = read<std::uint32_t>(bytes, at);
        e.b = read<std::uint32_t>(bytes, at);
        e.modes = read<std::uint8_t>(bytes, at);
        s.edges.push_back(e);
    }
    CHECK(at + 8 == bytes.size());  // then the checksum
    return s;
}

/// `built` with every pose and motion checked again under `settings` as a build checks
/// them; the kept poses in their order, the edges renumbered (as a repair stores them).
Stored filtered(const Stored& built, const PlanningSettings& settings) {
    const ModeEvaluator evaluator = settings.planning_evaluator();
    const double rho = settings.mechanism.characteristic_length();
    std::vector<std::uint8_t> modes(built.poses.size());
    std::vector<std::uint32_t> renumber(built.poses.size(), 0xFFFFFFFFu);
    Stored out;
    for (std::size_t p = 0; p < built.poses.size(); ++p) {
        modes[p] = static_cast<std::uint8_t>(evaluator.valid_modes(built.poses[p]).bits() & built.modes[p]);
        if (modes[p] == 0) continue;
        renumber[p] = static_cast<std::uint32_t>(out.poses.size());
        out.poses.push_back(built.poses[p]);
        out.modes.push_back(modes[p]);
    }
    for (const Stored::Edge& e : built.edges) {
        const std::uint8_t candidates = static_cast<std::uint8_t>(e.modes & modes[e.a] & modes[e.b]);
        if (candidates == 0) continue;
        const ModeSet ok = motion::motion_valid_modes(evaluator, built.poses[e.b], built.poses[e.a],
                                                      ModeSet(candidates), rho, settings.check_step);
        if (!ok.empty()) out.edges.push_back({renumber[e.a], renumber[e.b], ok.bits()});
    }
    return out;
}

using test::committed_scene;
using test::with_disc;

void check_repair(const PreparedRoadmap& built, const PlanningSettings& target, bool full) {
    RoadmapRepair report;
    const PreparedRoadmap repaired = built.repaired(target, &report);
    const Stored before = stored(built);
    const Stored expected = filtered(before, target);
    const Stored got = stored(repaired);
    CHECK(report.full == full);
    CHECK(repaired.difference(target).empty());
    // Something was dropped, else the comparison below proves little.
    REQUIRE(expected.edges.size() < before.edges.size());
    CHECK(got.poses.size() == expected.poses.size());
    CHECK(got.modes == expected.modes);
    CHECK(got.edges.size() == expected.edges.size());
    CHECK(got.edges == expected.edges);
    std::size_t moved = 0;  // poses not bit for bit those expected at their place
    for (std::size_t p = 0; p < std::min(got.poses.size(), expected.poses.size()); ++p)
        if (!motion::same_pose(got.poses[p], expected.poses[p])) ++moved;
    CHECK(moved == 0);
    // The report counts what went.
    CHECK(report.poses_dropped == before.poses.size() - expected.poses.size());
    CHECK(report.poses_checked <= before.poses.size());
    CHECK(report.edges_checked <= before.edges.size());
    CHECK(repaired.stats().motion_edges == built.stats().motion_edges - report.motion_edges_dropped);
}

}  // namespace

TEST_CASE("a repair keeps exactly what a full re-check of the roadmap in the new scene keeps", "[prepared][repair]") {
    PlanningSettings pegs;
    pegs.scene = committed_scene("pegs.json");
    RoadmapBuildOptions o;
    o.samples = 5000;
    o.seed = 7;
    const PreparedRoadmap built = PreparedRoadmap::build(pegs, o);

    SECTION("a disc on every layer in the middle of the cell") {
        PlanningSettings more = pegs;
        more.scene = with_disc(*pegs.scene, 3.5, 2.0, 0.1, std::nullopt);
        check_repair(built, more, false);
    }
    SECTION("a disc on the platform's layer") {
        PlanningSettings more = pegs;
        more.scene = with_disc(*pegs.scene, 3.0, 1.5, 0.15, std::vector<int>{pegs.scene->layers.platform});
        check_repair(built, more, false);
    }
    SECTION("other obstacles: the pegs removed, the wall added") {
        PlanningSettings wall = pegs;
        wall.scene = committed_scene("wall_gap.json");
        check_repair(built, wall, false);
    }
    SECTION("wider links: every pose and motion re-checked") {
        Scene wider = *pegs.scene;
        wider.link_radius *= 1.5;
        PlanningSettings changed = pegs;
        changed.scene = std::make_shared<const Scene>(wider);
        check_repair(built, changed, true);
    }
}

TEST_CASE("a roadmap built without a scene, repaired for one, re-checks everything", "[prepared][repair]") {
    RoadmapBuildOptions o;
    o.samples = 4000;
    const PreparedRoadmap built = PreparedRoadmap::build(PlanningSettings{}, o);
    PlanningSettings pegs;
    pegs.scene = committed_scene("pegs.json");
    check_repair(built, pegs, true);
}

}  // namespace test_roadmap_repair
