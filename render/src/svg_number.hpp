#pragma once
// The one number format of the SVG pictures: two decimals, as "%.2f" writes them.

#include <cstdio>
#include <string>

namespace vam::render_detail {

inline std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", v);
    return buffer;
}

}  // namespace vam::render_detail
