#pragma once
// The one check of a wrench argument, so that every entry point names its components alike.

#include <Eigen/Core>

namespace vam::detail {

/// Throws vam::Error (invalid input) naming "wrench[k] (f_x | f_y | m_z)" unless every component is finite.
void check_wrench(const Eigen::Vector3d& wrench);

}  // namespace vam::detail
