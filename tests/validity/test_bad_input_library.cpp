// Bad input at the library's public entry points: every rejection is a vam::Error of
// kind InvalidInput (or Io for files) naming the field; evaluation of a pose that is
// not finite or far outside the workspace gives the worst values, never NaN.

#include <catch2/catch.hpp>

#include <climits>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/collision/scene.hpp"
#include "vam/validity/workspace.hpp"

namespace test_bad_input_library {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `f`, requires a vam::Error of `kind` whose field contains `field`.
template <class F>
void require_error(F&& f, const std::string& field, vam::Error::Kind kind = vam::Error::Kind::InvalidInput) {
    try {
        f();
    } catch (const vam::Error& e) {
        INFO("field \"" << e.field() << "\", reason \"" << e.reason() << "\"");
        CHECK(e.kind() == kind);
        CHECK(e.field().find(field) != std::string::npos);
        CHECK_FALSE(e.reason().empty());
        return;
    }
    FAIL("no vam::Error thrown; expected one naming " << field);
}

void require_worst(const vam::ModeEvaluator& ev, const vam::Pose& pose) {
    INFO("pose (" << pose.x << ", " << pose.y << ", " << pose.phi << ")");
    vam::PoseEvaluation e;
    ev.evaluate(pose, e);
    CHECK_FALSE(e.reachable);
    CHECK(e.valid.empty());
    CHECK(ev.valid_modes(pose).empty());
    for (vam::ActuatingMode m : vam::all_actuating_modes()) {
        const vam::ModeIndices& a = e.modes[m.number() - 1];
        CHECK(a.inv_kappa == 0.0);
        CHECK(a.cos_psi == 0.0);
        CHECK(a.psi_deg() == Approx(90.0));
        CHECK_FALSE(a.valid);
        const vam::ModeIndices b = ev.evaluate(pose, m);
        CHECK(b.inv_kappa == 0.0);
        CHECK_FALSE(std::isnan(b.psi_deg()));
        CHECK_FALSE(ev.is_valid(pose, m));
    }
    vam::Posture q;
    CHECK_FALSE(vam::inverse_kinematics(ev.mechanism(), pose, q));
    CHECK_FALSE(vam::reachability(ev.mechanism(), pose).reachable);
}

}  // namespace

TEST_CASE("malformed geometry JSON is invalid input naming the source", "[bad-input][geometry]") {
    // nlohmann::json rejects a number beyond the range of a double as malformed.
    for (const std::string& text : std::vector<std::string>{"", " ", "[1e400]", "{", "}", "[]", "null", "1", "\"x\"", "{\"base_points\": }", "NaN",
                                   "{\"drive\": \"relative\",}", "{'drive': 'relative'}", "\xEF\xBB\xBF{}x",
                                   std::string("{\"drive\"\0: 1}", 13), std::string(100000, '['),
                                   std::string(100000, '{')}) {
        INFO("text \"" << text.substr(0, 40) << "\"");
        require_error([&] { vam::Geometry::from_json(text, "geom.json"); }, "geom.json");
    }
}

TEST_CASE("wrong geometry values name their key", "[bad-input][geometry]") {
    const std::vector<std::pair<std::string, std::string>> cases{
        {R"({"base_points": 3})", "base_points"},
        {R"({"base_points": [[0,0],[1,0]]})", "base_points"},
        {R"({"base_points": [[0,0],[1,0],[0,"1"]]})", "base_points[2]"},
        {R"({"base_points": [[0,0],[1,0],[0,1,2]]})", "base_points[2]"},
        {R"({"base_points": [[0,0],[1,0],[2,0]]})", "base_points"},
        {R"({"base_points": [[0,0],[0,0],[0,0]]})", "base_points"},
        {R"({"base_points": [[0,0],[1e-300,0],[0,1e-300]]})", "base_points"},
        {R"({"base_points": [[0,0],[1e308,0],[0,1e308]]})", "base_points"},
        {R"({"platform_points": [[0,0],[1,0],[0,1]]})", "platform_points[0]"},
        {R"({"platform_points": [[1,1],[2,2],[3,3]]})", "platform_points"},
        {R"({"proximal_lengths": [3,3]})", "proximal_lengths"},
        {R"({"proximal_lengths": [3,3,0]})", "proximal_lengths[2]"},
        {R"({"proximal_lengths": [3,-1,3]})", "proximal_lengths[1]"},
        {R"({"distal_lengths": [3,3,null]})", "distal_lengths[2]"},
        {R"({"distal_lengths": [true,3,3]})", "distal_lengths[0]"},
        {R"({"distal_lengths": {"a": 1}})", "distal_lengths"},
        {R"({"working_mode": "++"})", "working_mode"},
        {R"({"working_mode": "+++ "})", "working_mode"},
        {R"({"working_mode": "+x+"})", "working_mode"},
        {R"({"working_mode": 3})", "working_mode"},
        {R"({"drive": "Relative"})", "drive"},
        {R"({"drive": ""})", "drive"},
        {R"({"drive": ["relative"]})", "drive"},
        {R"({"base_point": [[0,0],[1,0],[0,1]]})", "base_point"},
        {R"({"": 1})", ""},
    };
    for (const auto& [text, field] : cases) {
        INFO(text);
        const std::string& json = text;  // a structured binding cannot be captured in C++17
        require_error([&] { vam::Geometry::from_json(json, "geom"); }, "geom." + field);
    }
}

TEST_CASE("geometry files that cannot be read are I/O errors", "[bad-input][geometry]") {
    require_error([] { vam::Geometry::load(VAM_BINARY_DIR "/no/such/geometry.json"); }, "geometry.json",
                  vam::Error::Kind::Io);
    // A directory opens but cannot be read. Geometry::load reports it as malformed JSON
    // (invalid input); the vam program reads files itself and reports I/O. Either way it
    // is a vam::Error naming the path.
    const std::string dir = VAM_BINARY_DIR;
    try {
        vam::Geometry::load(dir);
        FAIL("a directory was read as a geometry");
    } catch (const vam::Error& e) {
        CHECK(e.field().find(dir) != std::string::npos);
    }
}

TEST_CASE("a Geometry with non-finite or impossible values cannot become a Mechanism", "[bad-input][geometry]") {
    for (double bad : {kNaN, kInf, -kInf}) {
        INFO(bad);
        for (int i = 0; i < 3; ++i) {
            vam::Geometry g;
            g.base_points[i].x() = bad;
            require_error([&] { (void)vam::Mechanism{g}; }, "base_points[" + std::to_string(i) + "][0]");
            g = vam::Geometry{};
            g.platform_points[i].y() = bad;
            require_error([&] { (void)vam::Mechanism{g}; }, "platform_points[" + std::to_string(i) + "][1]");
            g = vam::Geometry{};
            g.proximal_lengths[i] = bad;
            require_error([&] { (void)vam::Mechanism{g}; }, "proximal_lengths[" + std::to_string(i) + "]");
            g = vam::Geometry{};
            g.distal_lengths[i] = bad;
            require_error([&] { (void)vam::Mechanism{g}; }, "distal_lengths[" + std::to_string(i) + "]");
        }
    }
    vam::Geometry g;
    g.distal_lengths[1] = -0.0;
    require_error([&] { (void)vam::Mechanism{g}; }, "distal_lengths[1]");
}

TEST_CASE("thresholds, index options and modes outside their ranges are rejected", "[bad-input][indices]") {
    for (double v : {kNaN, kInf, -kInf, -0.01, 1.0, 1.5}) {
        INFO(v);
        vam::Thresholds t;
        t.min_inv_kappa = v;
        require_error([&] { t.validate(); }, "min_inv_kappa");
    }
    for (double v : {kNaN, kInf, -kInf, 0.0, -5.0, 90.0000001, 1e300}) {
        INFO(v);
        vam::Thresholds t;
        t.max_psi_deg = v;
        require_error([&] { t.validate(); }, "max_psi_deg");
    }
    require_error([] { vam::Thresholds{}.tightened(kNaN, 0.0); }, "margin");
    require_error([] { vam::Thresholds{}.tightened(0.0, -1.0); }, "margin");
    require_error([] { vam::Thresholds{}.tightened(0.9, 0.0); }, "min_inv_kappa");
    require_error([] { vam::Thresholds{}.tightened(0.0, 75.0); }, "max_psi_deg");
    for (double v : {kNaN, kInf, -1.0, -1e-300}) {
        INFO(v);
        vam::IndexOptions o;
        o.normalizing_length = v;
        require_error([&] { o.validate(); }, "length");
    }
    for (const char* text : {"", "K", "J ", "JA", "jacobian"}) require_error([&] { vam::parse_condition_index(text); }, "");
    for (int n : {0, 9, -1, INT_MIN, INT_MAX}) {
        INFO(n);
        require_error([&] { vam::ActuatingMode::from_number(n); }, "actuating mode");
    }
    require_error([] { vam::ActuatingMode::from_mask(8); }, "mask");
    require_error([] { vam::ActuatingMode::from_mask(~0u); }, "mask");
    for (const char* text : {"", "++", "++++", "+-x", " +++", "+++\n"}) {
        require_error([&] { vam::WorkingMode::parse(text); }, "");
    }
}

TEST_CASE("the evaluator refuses invalid options", "[bad-input][indices]") {
    const vam::Mechanism m;
    vam::Thresholds t;
    t.max_psi_deg = kNaN;
    require_error([&] { (void)vam::ModeEvaluator(m, vam::IndexOptions{}, t); }, "max_psi_deg");
    vam::IndexOptions o;
    o.normalizing_length = -2.0;
    require_error([&] { (void)vam::ModeEvaluator(m, o); }, "length");
}

TEST_CASE("non-finite and absurd poses give the worst values, never NaN", "[bad-input][indices]") {
    const vam::Mechanism m;
    for (vam::ConditionIndex index : {vam::ConditionIndex::J, vam::ConditionIndex::A}) {
        vam::IndexOptions o;
        o.index = index;
        const vam::ModeEvaluator ev(m, o);
        for (double bad : {kNaN, kInf, -kInf, 1e308, -1e308}) {
            require_worst(ev, {bad, 2.9, 0.0});
            require_worst(ev, {5.0, bad, 0.0});
            require_worst(ev, {bad, bad, bad});
        }
        // A non-finite orientation at an otherwise central position.
        require_worst(ev, {5.0, 2.9, kNaN});
        require_worst(ev, {5.0, 2.9, kInf});
    }
}

TEST_CASE("extreme but finite geometries evaluate without NaN", "[bad-input][indices]") {
    struct Case {
        double scale, link;
    };
    // The ends of the accepted range of lengths, [1e-9, 1e9] (docs/conventions.md section 1).
    for (const Case c : {Case{1e-9, 1e-9}, Case{1e8, 1e8}, Case{1.0, 1e-9}, Case{1.0, 1e9}}) {
        INFO("scale " << c.scale << ", link " << c.link);
        vam::Geometry g;
        for (auto& p : g.base_points) p *= c.scale;
        for (auto& p : g.platform_points) p *= c.scale;
        g.proximal_lengths = {c.link, c.link, c.link};
        g.distal_lengths = {c.link, c.link, c.link};
        const vam::Mechanism m(g);
        const vam::ModeEvaluator ev(m);
        const vam::Box2 box = m.reachable_box();
        vam::PoseEvaluation e;
        for (int k = 0; k <= 20; ++k) {
            const vam::Pose pose{box.lo.x() + (box.hi.x() - box.lo.x()) * k / 20.0,
                                 box.lo.y() + (box.hi.y() - box.lo.y()) * (20 - k) / 20.0, 0.3 * k};
            ev.evaluate(pose, e);
            for (const vam::ModeIndices& a : e.modes) {
                CHECK(std::isfinite(a.inv_kappa));
                CHECK((a.inv_kappa >= 0.0 && a.inv_kappa <= 1.0));
                CHECK((a.cos_psi >= 0.0 && a.cos_psi <= 1.0));
                CHECK_FALSE(std::isnan(a.psi_deg()));
            }
        }
    }
}

TEST_CASE("workspace options, grids and sweeps outside their guards are rejected", "[bad-input][workspace]") {
    const vam::Mechanism m;
    for (int n : {-1, 0, 9, vam::PositionGrid::kMaxGridSize + 1, INT_MAX}) {
        INFO(n);
        require_error([&] { vam::PositionGrid::covering(m.reachable_box(), n); }, "grid");
        vam::WorkspaceOptions o;
        o.grid = n;
        require_error([&] { o.validate(); }, "grid");
    }
    const vam::Box2 empty{vam::Vec2(1.0, 1.0), vam::Vec2(1.0, 1.0)};
    require_error([&] { vam::PositionGrid::covering(empty, 50); }, "grid");
    const vam::Box2 nan_box{vam::Vec2(kNaN, 0.0), vam::Vec2(1.0, 1.0)};
    require_error([&] { vam::PositionGrid::covering(nan_box, 50); }, "grid");
    for (int threads : {0, -3, 257}) {
        vam::WorkspaceOptions o;
        o.threads = threads;
        require_error([&] { o.validate(); }, "threads");
    }
    vam::WorkspaceOptions o;
    o.kappa_a_length = kNaN;
    require_error([&] { o.validate(); }, "length");
    for (const vam::OrientationSweep s : {vam::OrientationSweep{kNaN, 25.0, 1.0}, vam::OrientationSweep{5.0, kInf, 1.0},
                                          vam::OrientationSweep{5.0, 25.0, 0.0}, vam::OrientationSweep{5.0, 25.0, -1.0},
                                          vam::OrientationSweep{25.0, 5.0, 1.0}, vam::OrientationSweep{0.0, 1e6, 1e-3}}) {
        INFO(s.lo_deg << " " << s.hi_deg << " " << s.step_deg);
        require_error([&] { s.validate(); }, "phi");
        require_error([&] { s.samples_rad(); }, "phi");
    }
    const vam::PositionGrid g = vam::PositionGrid::covering(m.reachable_box(), 10);
    require_error([&] { vam::largest_inscribed_disc(g, std::vector<std::uint8_t>(g.size() - 1, 1)); }, "mask");
}

TEST_CASE("scene messages print the shortest numbers that read back, not six decimals", "[bad-input][scene]") {
    const auto message = [](const std::string& json) {
        try {
            vam::Scene::from_json(json, "s.json");
        } catch (const vam::Error& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    // std::to_string wrote -0.000000 for both.
    CHECK_THAT(message(R"({"obstacles": [{"circle": {"center": [1, 2], "radius": -0.0}}]})"),
               Catch::EndsWith("circle radius must be positive, got -0"));
    CHECK_THAT(message(R"({"link_radius": -1e-07})"), Catch::EndsWith("must not be negative, got -1e-07"));
    CHECK_THAT(message(R"({"obstacles": [{"circle": {"center": [5000000.5, 2], "radius": 1}}]})"),
               Catch::Contains("got 5000000.5"));
}

}  // namespace test_bad_input_library
