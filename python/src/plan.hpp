#pragma once
// vam.plan, vam.trajectory and vam.demonstration_query (docs/conventions.md sections 5, 6, 8, 9).

#include <pybind11/pybind11.h>

namespace vam::python {

void bind_plan(pybind11::module_& m);
/// vam.Roadmap: prepared roadmaps (docs/conventions.md section 13); roadmap.cpp.
void bind_roadmap(pybind11::module_& m);

}  // namespace vam::python
