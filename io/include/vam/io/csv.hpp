#pragma once
// A strict reader for the small CSV files of the vam program: a required header, then
// rows of the same number of fields; every error names the line and the column.
//
// Accepted (docs/robustness.md): an optional UTF-8 byte-order mark, LF or CRLF line
// ends, blank lines anywhere, spaces and tabs around a field. Rejected: quoting, a
// header other than the expected one (extra columns included), a NUL byte.
// Numbers are plain decimal: [+-]digits[.digits][e[+-]digits]; no hexadecimal, no
// inf/nan, nothing beyond the largest double (1e400 is an error); a value below the
// smallest double (1e-400) reads as its nearest double. A line longer than
// kMaxCsvLineBytes is an error (a row of a few numbers is under 200 bytes; a 100 MB line
// of commas would otherwise become 100 million fields).

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vam::io {

constexpr std::size_t kMaxCsvLineBytes = 4096;

struct CsvRow {
    int line = 0;  // 1-based line number in the input
    std::vector<std::string> fields;
    std::shared_ptr<const std::vector<std::string>> header;
    std::shared_ptr<const std::string> source;  // names the input in messages
    /// "SOURCE line N, column NAME" for messages.
    std::string where(std::size_t column) const;
};

struct CsvTable {
    std::vector<std::string> header;
    std::vector<CsvRow> rows;
};

/// Calls `visit` for each data row in order, reusing one CsvRow, so memory does not
/// grow with the number of rows and time is linear in the text. The header must be
/// exactly `expected_header`. Throws vam::Error(InvalidInput) naming `source` and the
/// line; an input without a header is "SOURCE: is empty".
void for_each_csv_row(const std::string& text, const std::vector<std::string>& expected_header,
                      const std::string& source, const std::function<void(const CsvRow&)>& visit);

/// The whole table at once (for small inputs), with the rules of for_each_csv_row.
CsvTable parse_csv(const std::string& text, const std::vector<std::string>& expected_header,
                   const std::string& source);

/// The field as a finite double; throws naming the line and column.
double parse_number(const CsvRow& row, std::size_t column);
/// The field as a decimal integer in [-1e6, 1e6]; throws naming the line and column.
int parse_integer(const CsvRow& row, std::size_t column);

}  // namespace vam::io
