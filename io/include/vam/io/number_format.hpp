#pragma once
// How numbers are written in the project's CSV files and messages.

#include <string>

namespace vam::io {

/// "%.17g": enough digits to read back the same double.
std::string format_double(double value);

}  // namespace vam::io
