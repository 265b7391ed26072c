#include "vam/io/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "vam/base/error.hpp"

namespace vam::io {
namespace {

constexpr char kUtf8Bom[] = "\xEF\xBB\xBF";

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Splits [begin, end) at commas into `out`, trimming spaces and tabs, reusing the
// strings already in `out` so that a long input does not allocate per row.
void split(const char* begin, const char* end, std::vector<std::string>& out) {
    std::size_t n = 0;
    for (const char* start = begin;;) {
        const char* comma = static_cast<const char*>(std::memchr(start, ',', static_cast<std::size_t>(end - start)));
        const char* stop = comma ? comma : end;
        const char* b = start;
        const char* e = stop;
        while (b < e && is_blank(*b)) ++b;
        while (e > b && is_blank(e[-1])) --e;
        if (n == out.size()) out.emplace_back();
        out[n++].assign(b, e);
        if (!comma) break;
        start = comma + 1;
    }
    out.resize(n);
}

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
    return s;
}

// Plain decimal only: strtod alone would also take hexadecimal, "inf", "nan" and
// "infinity", which a coordinate file never means.
bool is_decimal(const std::string& f) {
    std::size_t i = 0;
    auto digits = [&] {
        const std::size_t from = i;
        while (i < f.size() && f[i] >= '0' && f[i] <= '9') ++i;
        return i - from;
    };
    if (i < f.size() && (f[i] == '+' || f[i] == '-')) ++i;
    std::size_t mantissa = digits();
    if (i < f.size() && f[i] == '.') {
        ++i;
        mantissa += digits();
    }
    if (mantissa == 0) return false;
    if (i < f.size() && (f[i] == 'e' || f[i] == 'E')) {
        ++i;
        if (i < f.size() && (f[i] == '+' || f[i] == '-')) ++i;
        if (digits() == 0) return false;
    }
    return i == f.size();
}

}  // namespace

std::string CsvRow::where(std::size_t column) const {
    std::string s = (source ? *source + " " : std::string()) + "line " + std::to_string(line);
    if (header && column < header->size()) s += ", column " + (*header)[column];
    return s;
}

void for_each_csv_row(const std::string& text, const std::vector<std::string>& expected_header,
                      const std::string& source, const std::function<void(const CsvRow&)>& visit) {
    const char* pos = text.data();
    const char* const end = text.data() + text.size();
    // A byte-order mark is what some spreadsheet programs put before the header.
    if (text.compare(0, 3, kUtf8Bom) == 0) pos += 3;
    CsvRow row;
    row.source = std::make_shared<const std::string>(source);
    bool have_header = false;
    for (int line_no = 1; pos < end; ++line_no) {
        const char* nl = static_cast<const char*>(std::memchr(pos, '\n', static_cast<std::size_t>(end - pos)));
        const char* line_end = nl ? nl : end;
        const char* const line_begin = pos;
        pos = nl ? nl + 1 : end;
        if (line_end > line_begin && line_end[-1] == '\r') --line_end;
        const auto length = static_cast<std::size_t>(line_end - line_begin);
        if (length > kMaxCsvLineBytes) {
            throw_invalid(source + " line " + std::to_string(line_no),
                          "is " + std::to_string(length) + " bytes long, above the bound of " +
                              std::to_string(kMaxCsvLineBytes) + " bytes a line");
        }
        if (std::find(line_begin, line_end, '\0') != line_end) {
            throw_invalid(source + " line " + std::to_string(line_no), "contains a NUL byte");
        }
        const char* first = line_begin;
        while (first < line_end && is_blank(*first)) ++first;
        if (first == line_end) continue;  // blank line
        split(line_begin, line_end, row.fields);
        if (!have_header) {
            if (row.fields != expected_header) {
                throw_invalid(source + " line " + std::to_string(line_no),
                              "header must be \"" + join(expected_header) + "\", got \"" +
                                  std::string(line_begin, length > 200 ? 200 : length) + "\"");
            }
            row.header = std::make_shared<const std::vector<std::string>>(row.fields);
            have_header = true;
            continue;
        }
        if (row.fields.size() != expected_header.size()) {
            throw_invalid(source + " line " + std::to_string(line_no),
                          "expected " + std::to_string(expected_header.size()) + " fields, got " +
                              std::to_string(row.fields.size()));
        }
        row.line = line_no;
        visit(row);
    }
    if (!have_header) throw_invalid(source, "is empty: expected the header \"" + join(expected_header) + "\"");
}

CsvTable parse_csv(const std::string& text, const std::vector<std::string>& expected_header,
                   const std::string& source) {
    CsvTable table;
    for_each_csv_row(text, expected_header, source, [&](const CsvRow& row) { table.rows.push_back(row); });
    table.header = expected_header;
    return table;
}

double parse_number(const CsvRow& row, std::size_t column) {
    const std::string& f = row.fields[column];
    if (f.empty()) throw_invalid(row.where(column), "is empty");
    if (!is_decimal(f)) throw_invalid(row.where(column), "is not a decimal number: \"" + f + "\"");
    errno = 0;
    const double v = std::strtod(f.c_str(), nullptr);
    // ERANGE also flags underflow, whose result (0 or a subnormal) is still the nearest
    // double: only overflow is an error.
    if (!std::isfinite(v) || (errno == ERANGE && std::abs(v) >= 1.0)) {
        throw_invalid(row.where(column), "is beyond the range of a double: \"" + f + "\"");
    }
    return v;
}

int parse_integer(const CsvRow& row, std::size_t column) {
    const std::string& f = row.fields[column];
    if (f.empty()) throw_invalid(row.where(column), "is empty");
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(f.c_str(), &end, 10);
    if (end != f.c_str() + f.size() || is_blank(f[0]) || errno == ERANGE || v < -1000000 || v > 1000000) {
        throw_invalid(row.where(column), "is not an integer: \"" + f + "\"");
    }
    return static_cast<int>(v);
}

}  // namespace vam::io
