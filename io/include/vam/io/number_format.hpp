#pragma once
// How numbers are written in the project's CSV files and messages.

#include <string>

namespace vam::io {

/// The shortest decimal text that reads back to exactly `value` (std::to_chars'
/// shortest form: 3.2 rather than 3.2000000000000002); "nan", "inf", "-inf" for the
/// non-finite values.
std::string format_double(double value);

}  // namespace vam::io
