// The one JSON reader: bounded depth and size, no repeated keys, for every document
// type (geometry, scene, design); a document at the limits still parses.

#include <catch2/catch.hpp>

#include <string>

#include <nlohmann/json.hpp>

#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/base/json_document.hpp"
#include "vam/collision/scene.hpp"

namespace test_json_document {

namespace {

std::string nested_arrays(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string refusal(const std::string& text) {
    try {
        (void)vam::parse_json_document(text, "doc.json");
    } catch (const vam::Error& e) {
        CHECK(e.kind() == vam::Error::Kind::InvalidInput);
        CHECK(e.field() == "doc.json");
        return e.reason();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("JSON documents nested past the depth limit are refused without recursion", "[json][bad-input]") {
    CHECK(contains(refusal(nested_arrays(100000)), "depth limit"));
    CHECK(contains(refusal("{\"a\":" + nested_arrays(vam::kMaxJsonDepth) + "}"), "depth limit"));
    // Objects count like arrays.
    std::string objects;
    for (int i = 0; i < 1000; ++i) objects += "{\"k\":";
    objects += "1" + std::string(1000, '}');
    CHECK(contains(refusal(objects), "depth limit"));
    // At the limit it parses.
    const nlohmann::json ok = vam::parse_json_document(nested_arrays(vam::kMaxJsonDepth), "doc.json");
    CHECK(ok.is_array());
    // Every loader goes through it.
    const std::string deep = "{\"base_points\": " + nested_arrays(100000) + "}";
    CHECK_THROWS_WITH(vam::Geometry::from_json(deep, "g.json"), Catch::Contains("depth limit"));
    CHECK_THROWS_WITH(vam::Scene::from_json("{\"obstacles\": " + nested_arrays(100000) + "}", "s.json"),
                      Catch::Contains("depth limit"));
}

TEST_CASE("JSON documents that repeat a key are refused, naming the key", "[json][bad-input]") {
    CHECK(contains(refusal(R"({"drive": "relative", "drive": "parallelogram"})"), "repeats the key \"drive\""));
    CHECK(contains(refusal(R"({"a": {"x": 1, "x": 2}})"), "\"x\""));
    // The same key in sibling objects is fine.
    CHECK(refusal(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})").empty());
    CHECK_THROWS_WITH(vam::Geometry::from_json(R"({"drive": "relative", "drive": "parallelogram"})", "g.json"),
                      Catch::Contains("repeats the key"));
}

TEST_CASE("JSON documents over the size limit are refused before parsing", "[json][bad-input]") {
    const std::string big(vam::kMaxJsonBytes + 1, ' ');
    CHECK(contains(refusal(big), "size limit"));
    CHECK(contains(refusal("[1, 2"), "malformed JSON"));
    CHECK_THROWS_WITH(vam::parse_json_object("[1]", "doc.json"), Catch::Contains("must be a JSON object"));
}

}  // namespace test_json_document
