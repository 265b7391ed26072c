#pragma once
// The poses of a vectorised call (mech.indices, mech.compliance, mech.deflection): x, y
// and phi_deg broadcast to one shape, or one (..., 3) array of (x, y, phi_deg) rows;
// every value finite, a bad one named by its element ("phi_deg[2, 1]").

#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "vam/kinematics/pose.hpp"

namespace vam::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

struct PoseArrays {
    std::vector<DoubleArray> arrays;  ///< x, y, phi_deg: C-contiguous, of one shape
    std::vector<py::ssize_t> shape;   ///< the broadcast shape (empty for one pose)
    std::size_t n = 0;                ///< poses
    const double* x() const { return arrays[0].data(); }
    const double* y() const { return arrays[1].data(); }
    const double* phi_deg() const { return arrays[2].data(); }
    Pose at(std::size_t i) const;     ///< pose i, phi in radians
};

/// The poses of a call. With y and phi_deg both None, x must be an (..., 3) array of
/// poses; one of them None alone is invalid input that says how to call (`example` is
/// the call shown, "mech.indices(poses, mode=1)").
PoseArrays pose_arrays(const py::object& x, const py::object& y, const py::object& phi_deg,
                       const std::string& example);

/// "x[2, 1]" for the element at flat index `flat` of an array of `shape` ("x" for a scalar).
std::string element_name(const char* name, std::size_t flat, const std::vector<py::ssize_t>& shape);

}  // namespace vam::python
