#pragma once
// Mechanism.inverse_dynamics: the torques of arrays of states (docs/dynamics.md).

#include <pybind11/pybind11.h>

#include "mechanism.hpp"

namespace vam::python {

void bind_dynamics(pybind11::module_& m, pybind11::class_<PyMechanism>& mechanism);

}  // namespace vam::python
