// Loading prepared roadmap files: what the file's geometry cannot make costly (many equal
// poses), and the order of the edges a file must keep (docs/planner.md, "Loading").

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include "vam/base/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"

namespace test_prepared_roadmap_load {

using namespace vam;
using namespace vam::planner;
using Catch::Matchers::Contains;

namespace {

// The file layout of docs/planner.md: a 116-byte header (sizes at bytes 12, 20, 28, 36),
// the fingerprint, 25 bytes a pose, 9 an edge, and the checksum of all before it.
constexpr std::size_t kHeader = 116, kPose = 25, kEdge = 9;

std::uint64_t get_u64(const std::string& s, std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<unsigned char>(s[at + i])) << (8 * i);
    return v;
}
void put_u64(std::string& s, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
void forge_checksum(std::string& s) { put_u64(s, s.size() - 8, roadmap_checksum(s.data(), s.size() - 8)); }

std::string small_roadmap() {
    RoadmapBuildOptions o;
    o.samples = 600;
    return PreparedRoadmap::build(PlanningSettings{}, o).to_bytes();
}

std::size_t poses_at(const std::string& s) { return kHeader + get_u64(s, 12) + get_u64(s, 20); }
std::size_t edges_at(const std::string& s) { return poses_at(s) + kPose * get_u64(s, 28); }

std::string refusal(const std::string& bytes) {
    try {
        PreparedRoadmap::from_bytes(bytes, "roadmap.bin");
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::InvalidInput);
        return e.what();
    }
    return "accepted";
}

}  // namespace

TEST_CASE("a forged file of many equal poses and no edges loads and plans", "[prepared][file]") {
    const std::string good = small_roadmap();
    const std::size_t n = 20000;
    std::string forged = good.substr(0, poses_at(good));
    put_u64(forged, 28, n);
    put_u64(forged, 36, 0);
    const std::string pose = good.substr(poses_at(good), kPose);
    for (std::size_t i = 0; i < n; ++i) forged += pose;
    forged.append(8, '\0');
    forge_checksum(forged);
    const PreparedRoadmap r = PreparedRoadmap::from_bytes(forged, "forged");
    CHECK(r.stats().poses == n);
    CHECK(r.stats().motion_edges == 0);
    CHECK(r.to_bytes() == forged);
    PlanQuery q;
    q.start = {4.2, 0.25, deg_to_rad(10.0)};
    q.goal = {7.65, 3.6, deg_to_rad(10.0)};
    const PlanResult p = r.plan(q);  // joined through one of the equal poses, or directly
    CHECK((p.status == PlanStatus::Solved || p.status == PlanStatus::NoPath));
}

TEST_CASE("a file whose edges are out of order is refused, naming the edge", "[prepared][file]") {
    const std::string good = small_roadmap();
    const std::size_t edges = get_u64(good, 36);
    REQUIRE(edges > 2);
    CHECK(refusal(good) == "accepted");
    // The first and the last edge swapped: the last joins later poses than the first.
    std::string swapped = good;
    const std::size_t at = edges_at(good);
    swapped.replace(at, kEdge, good, at + (edges - 1) * kEdge, kEdge);
    swapped.replace(at + (edges - 1) * kEdge, kEdge, good, at, kEdge);
    forge_checksum(swapped);
    CHECK_THAT(refusal(swapped), Contains("out of order") && Contains("edge 1 "));
    // An edge written from its later pose to its earlier.
    std::string reversed = good;
    reversed.replace(at, 4, good, at + 4, 4);
    reversed.replace(at + 4, 4, good, at, 4);
    forge_checksum(reversed);
    CHECK_THAT(refusal(reversed), Contains("edge 0 ") && Contains("out of order"));
    // Damage without a forged checksum is reported as damage.
    std::string damaged = good;
    damaged[at + 3] = static_cast<char>(0x7F);
    CHECK_THAT(refusal(damaged), Contains("checksum mismatch"));
}

}  // namespace test_prepared_roadmap_load
