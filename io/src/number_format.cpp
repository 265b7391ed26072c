#include "vam/io/number_format.hpp"

#include <cstdio>

namespace vam::io {

std::string format_double(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
}

}  // namespace vam::io
