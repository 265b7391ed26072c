// The vam program's strict CSV reader (apps/vam/csv.cpp) on arbitrary bytes: it may
// reject the input only with vam::Error(InvalidInput), and what it accepts must keep the
// reader's promises (header as expected, field counts, finite numbers).

#include <cmath>
#include <string>
#include <vector>

#include "vam/io/csv.hpp"
#include "fuzz_support.hpp"
#include "vam/base/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    static const std::vector<std::string> header{"x", "y", "phi_deg", "mode"};
    std::size_t rows = 0;
    try {
        vam::io::for_each_csv_row(text, header, "input", [&](const vam::io::CsvRow& row) {
            VAM_FUZZ_REQUIRE(row.fields.size() == header.size());
            VAM_FUZZ_REQUIRE(row.line >= 2);
            ++rows;
            for (std::size_t c = 0; c < 3; ++c) {
                try {
                    VAM_FUZZ_REQUIRE(std::isfinite(vam::io::parse_number(row, c)));
                } catch (const vam::Error& e) {
                    VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
                    VAM_FUZZ_REQUIRE(e.field().find("line") != std::string::npos);
                }
            }
            try {
                const int mode = vam::io::parse_integer(row, 3);
                VAM_FUZZ_REQUIRE(mode >= -1000000 && mode <= 1000000);
            } catch (const vam::Error& e) {
                VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
            }
        });
    } catch (const vam::Error& e) {
        VAM_FUZZ_REQUIRE(e.kind() == vam::Error::Kind::InvalidInput);
        VAM_FUZZ_REQUIRE(!e.reason().empty());
        return 0;
    }
    // Accepted: the whole-table reader must agree row for row.
    VAM_FUZZ_REQUIRE(vam::io::parse_csv(text, header, "input").rows.size() == rows);
    return 0;
}
