#pragma once
// Mechanism.workspace_tables: the paper's Tables 2 and 3 and the maps of Figures 3-4.

#include <pybind11/pybind11.h>

#include "mechanism.hpp"

namespace vam::python {

void bind_workspace(pybind11::module_& m, pybind11::class_<PyMechanism>& mechanism);

}  // namespace vam::python
