#pragma once
// vam.forward_kinematics, Mechanism.forward_kinematics and Mechanism.track_forward
// (docs/forward-kinematics.md).

#include <pybind11/pybind11.h>

#include "mechanism.hpp"

namespace vam::python {

void bind_forward(pybind11::module_& m, pybind11::class_<PyMechanism>& mechanism);

}  // namespace vam::python
