#include "vam/io/number_format.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace vam::io {

std::string format_double(double value) {
    // std::to_chars without a precision writes the shortest text that reads back to
    // exactly `value` (0.1 rather than %.17g's 0.10000000000000001).
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char buffer[32];
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
    if (r.ec != std::errc{}) return "nan";  // cannot happen: 32 characters hold any double
    return std::string(buffer, r.ptr);
}

}  // namespace vam::io
