#pragma once
// Numbers in messages: the shortest text that reads back to the same double
// (std::to_chars), as vam::io::format_double writes them in files. A pose's text is
// vam/kinematics/pose_text.hpp.

#include <charconv>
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

}  // namespace vam
