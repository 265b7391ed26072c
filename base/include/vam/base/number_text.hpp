#pragma once
// Numbers in messages: the shortest text that reads back to the same double
// (std::to_chars), as vam::io::format_double writes them in files. A pose's text is
// vam/kinematics/pose_text.hpp.

#include <charconv>
#include <cstdio>
#include <string>
#include <system_error>

namespace vam {

/// 4.2 rather than %.17g's 4.2000000000000002; "nan" / "inf" / "-inf" as printf.
inline std::string number_text(double value) {
    if (value != value) return "nan";
    char buffer[32];
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
    return r.ec == std::errc{} ? std::string(buffer, r.ptr) : std::string("nan");
}

/// Six significant digits (printf's %g: 0.1, 1e+06): for a limit or a budget in a message,
/// where the shortest exact text would only add noise.
inline std::string short_number_text(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
}

}  // namespace vam
