#pragma once
// The infinity the timing sources use for "no bound", defined once for all of them.

#include <limits>

namespace vam::trajectory_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace vam::trajectory_detail
