#pragma once
// Mechanism.indices: the kinetostatic indices of arrays of poses (docs/conventions.md sections 3, 9).

#include <pybind11/pybind11.h>

#include "mechanism.hpp"

namespace vam::python {

void bind_indices(pybind11::module_& m, pybind11::class_<PyMechanism>& mechanism);

}  // namespace vam::python
