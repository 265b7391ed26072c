// vam workspace on a geometry with a torque limit and gravity: the payload capacity maps
// (docs/dynamics.md, "Payload capacity"). The CSV's VAM column is the best mode's value,
// and at a sample of positions `vam indices`, run on the same geometry with the capacity
// added to the platform's mass, finds the best mode's worst actuator on its limit.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace test_cli_payload {

using namespace vam::test;

namespace {

const std::string kUpright = std::string(VAM_SOURCE_DIR) + "/examples/geometries/tabletop_upright.json";

double value(const std::string& field) {
    return field == "inf" ? std::numeric_limits<double>::infinity() : std::stod(field);
}

}  // namespace

TEST_CASE("vam workspace: the payload capacity maps per mode and the VAM's, held at the limit",
          "[cli][workspace][payload]") {
    const fs::path dir = scratch_dir("cli_payload", "maps");
    fs::remove_all(dir / "maps");
    REQUIRE(run_vam("workspace --table 2 --grid 41 --phi 12 --geometry \"" + kUpright + "\" --svg maps --json w.json",
                    dir) == 0);
    CHECK(slurp(dir / "stdout.txt").find("Payload capacity at P") != std::string::npos);
    for (const std::string name : {"am1", "am2", "am3", "am4", "am5", "am6", "am7", "am8", "vam"}) {
        INFO(name);
        const std::string svg = slurp(dir / "maps" / ("payload_" + name + ".svg"));
        CHECK(svg.rfind("<svg", 0) == 0);
        CHECK(svg.find("x (m)") != std::string::npos);
    }
    const auto rows = read_csv(slurp(dir / "maps" / "payload_phi.csv"));
    REQUIRE(rows.at(0) == std::vector<std::string>{"x", "y", "am1", "am2", "am3", "am4", "am5", "am6", "am7", "am8",
                                                   "vam", "best_mode"});
    std::vector<std::size_t> sample;
    for (std::size_t k = 1; k < rows.size(); ++k) {
        const auto& r = rows[k];
        REQUIRE(r.size() == 12);
        double best = -1.0;
        int mode = 0;
        for (int m = 1; m <= 8; ++m) {
            if (r[1 + m].empty()) continue;
            if (value(r[1 + m]) > best) best = value(r[1 + m]), mode = m;
        }
        INFO("row " << k);
        if (mode == 0) {
            CHECK(r[10].empty());
            CHECK(r[11] == "0");
            continue;
        }
        CHECK(value(r[10]) == best);
        CHECK(value(r[1 + std::stoi(r[11])]) == best);
        if (std::isfinite(best) && best > 0.0 && k % 37 == 0) sample.push_back(k);
    }
    REQUIRE(sample.size() >= 5);
    // The JSON summary: the VAM's largest value is the CSV's.
    const auto doc = nlohmann::json::parse(slurp(dir / "w.json"));
    double top = 0.0;
    for (std::size_t k = 1; k < rows.size(); ++k)
        if (!rows[k][10].empty() && rows[k][10] != "inf") top = std::max(top, std::stod(rows[k][10]));
    CHECK(doc.at("payload_capacity").at("modes").at("VAM").at("max").get<double>() == Approx(top).epsilon(1e-12));

    // At the capacity the best mode's worst actuator is on its limit, by vam indices with
    // the mass on the platform (at P) instead.
    auto geometry = nlohmann::json::parse(slurp(kUpright));
    const double platform = geometry["dynamics"]["platform"]["mass"].get<double>();
    for (std::size_t k : sample) {
        const auto& r = rows[k];
        INFO("row " << k << ": (" << r[0] << ", " << r[1] << "), mode " << r[11] << ", " << r[10] << " kg");
        geometry["dynamics"]["platform"]["mass"] = platform + std::stod(r[10]);
        std::ofstream(dir / "heavy.json") << geometry.dump();
        std::ofstream(dir / "pose.csv") << "x,y,phi_deg,mode\n" << r[0] << "," << r[1] << ",12," << r[11] << "\n";
        REQUIRE(run_vam("indices --input pose.csv --geometry heavy.json", dir) == 0);
        const auto out = read_csv(slurp(dir / "stdout.txt"));
        const auto column = std::find(out[0].begin(), out[0].end(), "static_torque_ratio") - out[0].begin();
        REQUIRE(column < static_cast<long>(out[0].size()));
        CHECK(std::stod(out.at(1).at(static_cast<std::size_t>(column))) == Approx(1.0).epsilon(1e-6));
    }
}

TEST_CASE("vam workspace: no payload maps without a torque limit and gravity", "[cli][workspace][payload]") {
    const fs::path dir = scratch_dir("cli_payload", "none");
    fs::remove_all(dir / "maps");
    REQUIRE(run_vam("workspace --table 2 --grid 41 --svg maps --json w.json", dir) == 0);
    CHECK_FALSE(fs::exists(dir / "maps" / "payload_vam.svg"));
    CHECK(slurp(dir / "stdout.txt").find("Payload capacity") == std::string::npos);
    CHECK_FALSE(nlohmann::json::parse(slurp(dir / "w.json")).contains("payload_capacity"));
}

}  // namespace test_cli_payload
