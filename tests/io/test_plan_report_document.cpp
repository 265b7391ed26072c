// PlannerReport (vam/path/planner_report.hpp) and how plan.json writes it: the figures a
// planner reports of its own run, which the path layer stores without meaning.

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "vam/io/plan_document.hpp"
#include "vam/path/planner_report.hpp"

namespace test_plan_report_document {

using vam::PlannerReport;
using Kind = PlannerReport::Entry::Kind;

TEST_CASE("PlannerReport keeps each figure once in the order first set with its kind", "[path][report]") {
    PlannerReport r;
    CHECK(r.empty());
    r.set_number("a", 1.5);
    r.set_integer("b", 7);
    r.set_text("c", "word");
    r.set_number("a", 2.5);  // replaced in place
    REQUIRE(r.entries().size() == 3);
    CHECK(r.entries()[0].key == "a");
    CHECK(r.entries()[1].key == "b");
    CHECK(r.entries()[2].key == "c");
    CHECK(r.number("a") == 2.5);
    CHECK(r.integer("b") == 7);
    CHECK(r.number("b") == 7.0);  // an integer reads as a number too
    CHECK(r.text("c") == "word");
    // A figure of another kind, or none, gives the fallback.
    CHECK(r.integer("a", -1) == -1);
    CHECK(r.text("a", "none") == "none");
    CHECK(r.number("c", -2.0) == -2.0);
    CHECK(r.number("missing", 4.0) == 4.0);
    CHECK_FALSE(r.has("missing"));
    // A figure replaced by one of another kind takes that kind.
    r.set_text("b", "seven");
    CHECK(r.find("b")->kind == Kind::Text);
    CHECK(r.integer("b", -1) == -1);
    CHECK(r.text("b") == "seven");
}

TEST_CASE("PlannerReport groups keep their members", "[path][report]") {
    PlannerReport members;
    members.set_number("x", 0.25);
    members.set_integer("n", 3, /*in_document=*/false);
    PlannerReport r;
    r.set_group("g", members);
    CHECK(r.find("g")->kind == Kind::Group);
    const PlannerReport back = r.group("g");
    CHECK(back.number("x") == 0.25);
    CHECK(back.integer("n") == 3);
    CHECK_FALSE(back.find("n")->in_document);
    CHECK(r.group("missing").empty());
    CHECK(r.group("g").group("x").empty());  // not a group
}

TEST_CASE("plan.json writes the report's figures meant for it and no others", "[io][report]") {
    vam::PlanResult result;
    result.planner = "test";
    const nlohmann::json bare = vam::io::plan_document(result);
    CHECK(bare.at("planner_memory_mb") == 0.0);  // present either way
    CHECK_FALSE(bare.contains("objective"));

    result.report.set_number("planner_memory_mb", 12.5);
    result.report.set_integer("count", 4);
    result.report.set_text("objective", "duration");
    result.report.set_number("hidden", 1.0, /*in_document=*/false);
    PlannerReport g;
    g.set_text("candidate", "one");
    g.set_number("inner_hidden", 2.0, /*in_document=*/false);
    PlannerReport nested;
    nested.set_integer("deep", 9);
    g.set_group("nested", nested);
    result.report.set_group("duration", g);
    const nlohmann::json j = vam::io::plan_document(result);
    CHECK(j.at("planner_memory_mb") == 12.5);
    CHECK(j.at("count").is_number_integer());
    CHECK(j.at("count") == 4);
    CHECK(j.at("objective") == "duration");
    CHECK_FALSE(j.contains("hidden"));
    CHECK(j.at("duration").at("candidate") == "one");
    CHECK_FALSE(j.at("duration").contains("inner_hidden"));
    CHECK(j.at("duration").at("nested").at("deep") == 9);
    // The fields of the path layer itself are untouched by the report.
    CHECK(j.at("planner") == "test");
    CHECK(j.at("status") == "no_path");
}

}  // namespace test_plan_report_document
