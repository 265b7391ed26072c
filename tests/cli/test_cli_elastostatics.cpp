// vam indices --process-wrench: the columns dx,dy,dphi_deg after the others, equal to the
// library's deflection() converted to geometry units and degrees, consistent with
// compliance() (d = C w, C symmetric positive definite, so the platform gives along the
// load: w.d > 0); empty where C is unbounded; bad wrenches and a geometry without an
// elastostatics object refused naming the option.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "vam/elastostatics/compliance.hpp"

namespace test_cli_elastostatics {

using namespace vam;
using namespace vam::test;

namespace {

const std::string kStiff = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_stiff.json";

void write(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// The poses: reachable ones in all modes and one mode, and an unreachable one.
const char* kPoses = "x,y,phi_deg,mode\n5,2.9,10,0\n4.2,3.3,-20,0\n6.1,1.7,25,5\n3.9,0.9,0,0\n100,100,0,3\n";

// CSV rows with every field, trailing empty ones included.
std::vector<std::vector<std::string>> rows_of(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> fields(1);
        for (char ch : line) {
            if (ch == ',') fields.emplace_back();
            else fields.back() += ch;
        }
        rows.push_back(fields);
    }
    return rows;
}

}  // namespace

TEST_CASE("vam indices --process-wrench: dx dy dphi_deg are the library's deflection", "[cli][elastostatics][indices]") {
    const fs::path dir = scratch_dir("cli_elastostatics", "columns");
    write(dir / "poses.csv", kPoses);
    const Eigen::Vector3d w(3.0, -20.0, 0.7);  // N, N m
    REQUIRE(run_vam("indices --geometry \"" + kStiff + "\" --input poses.csv --process-wrench 3,-20,0.7", dir) == 0);
    const auto rows = rows_of(slurp(dir / "stdout.txt"));
    REQUIRE(rows.size() == 1 + 8 + 8 + 1 + 8 + 1);
    // The geometry has a torque limit: static_torque_ratio, then the deflection, last.
    const std::vector<std::string> header{"x", "y", "phi_deg", "mode", "reachable", "inv_kappa", "psi_deg", "valid",
                                          "static_torque_ratio", "dx", "dy", "dphi_deg"};
    REQUIRE(rows[0] == header);
    const std::size_t k = 9;  // dx

    const Mechanism m(Geometry::load(kStiff));
    const ElastostaticModel model(m);
    ElastostaticData data;
    const double unit = model.length_unit();
    REQUIRE(unit == 0.05);  // the file's dynamics object: 5 cm per geometry unit
    int bounded = 0, unbounded = 0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        INFO("row " << r);
        const Pose pose{std::stod(f[0]), std::stod(f[1]), deg_to_rad(std::stod(f[2]))};
        const ActuatingMode mode = ActuatingMode::from_number(std::stoi(f[3]));
        const ModeDeflection d = deflection(model, data, pose, mode, w);
        const ModeCompliance c = compliance(model, data, pose, mode);
        REQUIRE(f.size() == header.size());
        if (f[k].empty()) {  // three empty fields: C is unbounded there
            REQUIRE(f[k + 1].empty());
            REQUIRE(f[k + 2].empty());
            REQUIRE_FALSE(d.bounded());
            REQUIRE_FALSE(c.bounded());
            ++unbounded;
            continue;
        }
        REQUIRE(d.bounded());
        // The columns in SI: metres and radians.
        const Eigen::Vector3d csv(std::stod(f[k]) * unit, std::stod(f[k + 1]) * unit, deg_to_rad(std::stod(f[k + 2])));
        for (int i = 0; i < 3; ++i) REQUIRE(csv[i] == Approx(d.displacement[i]).epsilon(1e-12).margin(1e-300));
        // d = C w, with C from the other call.
        const Eigen::Vector3d cw = c.matrix * w;
        for (int i = 0; i < 3; ++i) REQUIRE(csv[i] == Approx(cw[i]).epsilon(1e-9).margin(1e-15 * cw.norm()));
        // C symmetric positive definite: the load does positive work on the deflection.
        REQUIRE((c.matrix - c.matrix.transpose()).norm() <= 1e-12 * c.matrix.norm());
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (c.matrix + c.matrix.transpose()));
        REQUIRE(eigen.eigenvalues().minCoeff() > 0.0);
        REQUIRE(w.dot(csv) > 0.0);
        ++bounded;
    }
    CHECK(bounded >= 20);
    CHECK(unbounded >= 1);  // the unreachable pose
    // The model is linear: twice the wrench, twice the deflection.
    REQUIRE(run_vam("indices --geometry \"" + kStiff + "\" --input poses.csv --process-wrench 6,-40,1.4", dir) == 0);
    const auto doubled = rows_of(slurp(dir / "stdout.txt"));
    REQUIRE(doubled.size() == rows.size());
    for (std::size_t r = 1; r < rows.size(); ++r) {
        if (rows[r][k].empty()) continue;
        for (std::size_t i = k; i < k + 3; ++i) REQUIRE(std::stod(doubled[r][i]) == Approx(2.0 * std::stod(rows[r][i])).epsilon(1e-12));
    }
}

TEST_CASE("vam indices: no deflection columns without --process-wrench", "[cli][elastostatics][indices]") {
    const fs::path dir = scratch_dir("cli_elastostatics", "without");
    write(dir / "poses.csv", kPoses);
    REQUIRE(run_vam("indices --geometry \"" + kStiff + "\" --input poses.csv", dir) == 0);
    const auto rows = rows_of(slurp(dir / "stdout.txt"));
    REQUIRE(rows.at(0).size() == 9);
    REQUIRE(rows.at(0).back() == "static_torque_ratio");
}

TEST_CASE("vam indices --process-wrench: bad wrenches and a geometry without elastostatics are refused",
          "[cli][elastostatics][indices][bad-input]") {
    const fs::path dir = scratch_dir("cli_elastostatics", "bad");
    write(dir / "poses.csv", kPoses);
    write(dir / "plain.json", R"({"drive": "parallelogram"})");
    const std::string base = "indices --input poses.csv --geometry \"" + kStiff + "\" --process-wrench ";
    const std::pair<std::string, std::string> cases[] = {
        {"1,2", "--process-wrench: expected fx, fy, mz"},
        {"1,x,3", "--process-wrench FY: must be a decimal number"},
        {"1,2,3,4", "--process-wrench: expected"},
        {"nan,0,0", "--process-wrench FX: must be a decimal number"},
        {"0,1e10,0", "--process-wrench FY: above the bound 1000000000"},
        {"0,0,0x10", "--process-wrench MZ: must be a decimal number"},
    };
    for (const auto& [text, message] : cases) {
        INFO(text);
        CHECK(run_vam(base + text, dir) == 3);
        CHECK(slurp(dir / "stdout.txt").empty());
        CHECK(slurp(dir / "stderr.txt").find("vam: invalid input: " + message) != std::string::npos);
    }
    // The option needs the model: the paper's geometry and one without the object name it.
    CHECK(run_vam("indices --input poses.csv --process-wrench 0,-20,0", dir) == 3);
    CHECK(slurp(dir / "stdout.txt").empty());
    CHECK(slurp(dir / "stderr.txt").find("--process-wrench: needs an elastostatics object in the geometry") !=
          std::string::npos);
    CHECK(run_vam("indices --input poses.csv --geometry plain.json --process-wrench 0,-20,0", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("plain.json has none") != std::string::npos);
}

TEST_CASE("vam workspace --process-wrench: a deflection map per mode and the VAM's, the smallest over the modes",
          "[cli][elastostatics][workspace]") {
    const fs::path dir = scratch_dir("cli_elastostatics", "workspace");
    fs::remove_all(dir / "maps");
    const std::string run = "workspace --table 2 --grid 21 --phi 12 --geometry \"" + kStiff + "\" --svg maps --json w.json";
    REQUIRE(run_vam(run + " --process-wrench 2,-20,0.5", dir) == 0);
    for (const std::string name : {"am1", "am2", "am3", "am4", "am5", "am6", "am7", "am8", "vam"}) {
        INFO(name);
        const std::string svg = slurp(dir / "maps" / ("deflection_" + name + ".svg"));
        CHECK(svg.rfind("<svg", 0) == 0);
        CHECK(svg.find("Deflection |(\u03b4x, \u03b4y)| of P under (2, -20, 0.5) N, N m, \u03c6 = 12\u00b0") != std::string::npos);
    }
    const auto rows = rows_of(slurp(dir / "maps" / "deflection_phi.csv"));
    REQUIRE(rows.at(0) == std::vector<std::string>{"x", "y", "am1", "am2", "am3", "am4", "am5", "am6", "am7", "am8",
                                                   "vam", "best_mode"});
    const nlohmann::json doc = nlohmann::json::parse(slurp(dir / "w.json")).at("deflection");
    REQUIRE(rows.size() == 1 + doc.at("positions").get<std::size_t>());

    const Mechanism m(Geometry::load(kStiff));
    const ElastostaticModel model(m);
    ElastostaticData data;
    const Eigen::Vector3d w(2.0, -20.0, 0.5);
    const double inf = std::numeric_limits<double>::infinity();
    std::array<long, 9> bounded{};
    std::array<double, 9> smallest;
    smallest.fill(inf);
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const auto& f = rows[r];
        INFO("row " << r);
        REQUIRE(f.size() == 12);
        const Pose pose{std::stod(f[0]), std::stod(f[1]), deg_to_rad(12.0)};
        double best = inf;
        int best_mode = 0;
        for (int n = 1; n <= 8; ++n) {
            // Each mode's value is the library's |(dx, dy)| in geometry units, recomputed here.
            const ModeDeflection d = deflection(model, data, pose, ActuatingMode::from_number(n), w);
            const std::string& cell = f[static_cast<std::size_t>(n + 1)];
            REQUIRE(cell.empty() == !d.bounded());
            if (cell.empty()) continue;
            const double v = std::stod(cell);
            REQUIRE(v == Approx(d.translation() / model.length_unit()).epsilon(1e-12));
            ++bounded[static_cast<std::size_t>(n - 1)];
            smallest[static_cast<std::size_t>(n - 1)] = std::min(smallest[static_cast<std::size_t>(n - 1)], v);
            if (v < best) {
                best = v;
                best_mode = n;
            }
        }
        // The VAM's map is the smallest over the modes, at the mode that gives it.
        REQUIRE(f[10].empty() == (best_mode == 0));
        if (best_mode > 0) {
            REQUIRE(std::stod(f[10]) == best);
            ++bounded[8];
            smallest[8] = std::min(smallest[8], best);
        }
        REQUIRE(std::stoi(f[11]) == best_mode);
    }
    CHECK(bounded[8] > 100);
    // The JSON's summary agrees with the CSV.
    const double vam_min = *std::min_element(smallest.begin(), smallest.begin() + 8);
    CHECK(smallest[8] == vam_min);
    for (int k = 0; k < 9; ++k) {
        const nlohmann::json& e = doc.at("modes").at(k == 8 ? std::string("VAM") : std::to_string(k + 1));
        INFO("mode " << k + 1);
        CHECK(e.at("bounded_positions").get<long>() == bounded[static_cast<std::size_t>(k)]);
        CHECK(e.at("min").get<double>() == smallest[static_cast<std::size_t>(k)]);
    }
    CHECK(doc.at("wrench") == nlohmann::json::array({2.0, -20.0, 0.5}));

    // Without the option no deflection file; without the model, refused before any work.
    fs::remove_all(dir / "maps");
    REQUIRE(run_vam(run, dir) == 0);
    CHECK_FALSE(fs::exists(dir / "maps" / "deflection_vam.svg"));
    CHECK_FALSE(nlohmann::json::parse(slurp(dir / "w.json")).contains("deflection"));
    fs::remove_all(dir / "maps");
    fs::remove(dir / "w.json");
    CHECK(run_vam("workspace --table 2 --grid 21 --svg maps --json w.json --process-wrench 0,-20,0", dir) == 3);
    CHECK(slurp(dir / "stderr.txt").find("--process-wrench: needs an elastostatics object in the geometry") !=
          std::string::npos);
    CHECK_FALSE(fs::exists(dir / "maps"));
    CHECK_FALSE(fs::exists(dir / "w.json"));
}

}  // namespace test_cli_elastostatics
