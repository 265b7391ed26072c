#include <catch2/catch.hpp>

#include <string>

#include "input_errors.hpp"
#include "vam/base/error.hpp"
#include "vam/collision/scene.hpp"

namespace test_scene {

using namespace vam;

namespace {

/// The message of a scene file's error.
std::string error_of(const std::string& json) {
    return test::invalid_input([&] { Scene::from_json(json, "s"); }, false);
}
using test::contains;

}  // namespace

TEST_CASE("scene JSON: every key optional, values read, round trip") {
    const Scene empty = Scene::from_json("{}");
    CHECK(empty.obstacles.empty());
    CHECK(empty.link_radius == 0.1);
    CHECK(empty.platform_radius == 0.0);
    CHECK(empty.clearance == 0.0);
    CHECK(empty.layers.proximal == 0);
    CHECK(empty.layers.distal == 1);
    CHECK(empty.layers.platform == 2);
    CHECK(empty.self_interference);

    const Scene s = Scene::from_json(R"({"obstacles": [
        {"polygon": [[0, 0], [0, 1], [1, 1], [1, 0]]},
        {"circle": {"center": [5, 3], "radius": 0.25}, "layers": [1, 7]}],
        "link_radius": 0.05, "platform_radius": 0.2, "clearance": 0.01,
        "layers": {"distal": 0}, "self_interference": false})");
    REQUIRE(s.obstacles.size() == 2);
    // The clockwise square is stored counter-clockwise.
    const auto& p = s.obstacles[0].polygon;
    REQUIRE(p.size() == 4);
    double area2 = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) area2 += p[k].x() * p[(k + 1) % 4].y() - p[k].y() * p[(k + 1) % 4].x();
    CHECK(area2 == Approx(2.0));
    CHECK(s.obstacles[0].on_layer(0));
    CHECK(s.obstacles[0].on_layer(42));
    CHECK(s.obstacles[1].shape == Obstacle::Shape::Circle);
    CHECK(s.obstacles[1].radius == 0.25);
    CHECK(s.obstacles[1].on_layer(7));
    CHECK_FALSE(s.obstacles[1].on_layer(0));
    CHECK(s.layers.distal == 0);
    CHECK(s.layers.platform == 2);
    CHECK_FALSE(s.self_interference);

    const Scene back = Scene::from_json(s.to_json());
    REQUIRE(back.obstacles.size() == 2);
    CHECK(back.obstacles[0].polygon == s.obstacles[0].polygon);
    CHECK(back.obstacles[1].center == s.obstacles[1].center);
    CHECK(*back.obstacles[1].layers == std::vector<int>{1, 7});
    CHECK(back.link_radius == 0.05);
    CHECK(back.clearance == 0.01);
    CHECK(back.layers.distal == 0);
    CHECK_FALSE(back.self_interference);
}

TEST_CASE("scene JSON: every error of docs/conventions.md section 7 names the item, obstacles from 1") {
    CHECK(contains(error_of(R"({"walls": []})"), "s.walls"));
    CHECK(contains(error_of(R"({"obstacles": [{"circle": {"center": [0, 0], "radius": 1}},
                                              {"polygon": [[0, 0], [1, 1]]}]})"),
                   "s obstacle 2: polygon has 2 vertices"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}]})"),
                   "s obstacle 1: polygon is self-intersecting"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0, 0], [2, 2], [2, 0], [0, 1]]}]})"),
                   "s obstacle 1: polygon is self-intersecting"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0, 0], [1, 1], [2, 2]]}]})"),
                   "s obstacle 1: polygon has zero area"));
    CHECK(contains(error_of(R"({"obstacles": [{"circle": {"center": [0, 0], "radius": 0}}]})"),
                   "s obstacle 1: circle radius must be positive"));
    CHECK(contains(error_of(R"({"obstacles": [{"circle": {"center": [0, 0], "radius": -1}}]})"), "s obstacle 1"));
    CHECK(contains(error_of(R"({"obstacles": [{"circle": {"center": [0, 0]}}]})"), "s obstacle 1"));
    CHECK(contains(error_of(R"({"obstacles": [{"square": 1}]})"), "s obstacle 1: unknown key \"square\""));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0,0],[1,0],[0,1]], "circle": {"center": [0, 0], "radius": 1}}]})"),
                   "exactly one"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0,0],[1,0],[0,"a"]]}]})"), "s obstacle 1 vertex 3"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0,0],[1,0],[0,1]], "layers": [0.5]}]})"),
                   "s obstacle 1 layers"));
    CHECK(contains(error_of(R"({"link_radius": -0.1})"), "s.link_radius: must not be negative"));
    CHECK(contains(error_of(R"({"platform_radius": -1})"), "s.platform_radius"));
    CHECK(contains(error_of(R"({"clearance": -0.01})"), "s.clearance"));
    CHECK(contains(error_of(R"({"layers": {"elbow": 1}})"), "s.layers.elbow"));
    CHECK(contains(error_of(R"({"self_interference": 1})"), "s.self_interference"));
    CHECK(contains(error_of("[1, 2"), "malformed JSON"));
    CHECK(contains(error_of(R"({"obstacles": [{"polygon": [[0,0],[1,0],[6e52,1]]}]})"), "s obstacle 1 vertex 3: must lie within"));
    CHECK(contains(error_of(R"({"obstacles": [{"circle": {"center": [0, 0], "radius": 1e300}}]})"), "s obstacle 1 radius"));
    // A closing vertex equal to the first is not a fourth vertex; a triangle is enough.
    CHECK(error_of(R"({"obstacles": [{"polygon": [[0,0],[1,0],[0,1],[0,0]]}]})") == "(accepted)");
}

TEST_CASE("scene files: a missing file is an I/O error") {
    try {
        Scene::load("/nonexistent/scene.json");
        FAIL("accepted a missing file");
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::Io);
    }
}

}  // namespace test_scene
