#pragma once
// Mechanism.compliance and Mechanism.deflection: the elastostatics of arrays of poses
// (docs/elastostatics.md).

#include <pybind11/pybind11.h>

#include "mechanism.hpp"

namespace vam::python {

void bind_elastostatics(pybind11::module_& m, pybind11::class_<PyMechanism>& mechanism);

}  // namespace vam::python
