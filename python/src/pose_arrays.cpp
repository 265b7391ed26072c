#include "pose_arrays.hpp"

#include <algorithm>
#include <cmath>

#include "convert.hpp"
#include "vam/base/error.hpp"

namespace vam::python {
namespace {

/// Column k of an (..., 3) array of poses.
py::object pose_column(const py::object& poses, int k) {
    const auto array = DoubleArray::ensure(poses);
    if (!array || array.ndim() < 1 || array.shape(array.ndim() - 1) != 3) {
        throw_invalid("x", "with y and phi_deg left out must be an (..., 3) array of poses (x, y, phi_deg), got " +
                               std::string(py::str(py::type::of(poses).attr("__name__"))) +
                               (array ? " of shape " + std::string(py::str(array.attr("shape"))) : std::string()));
    }
    return array[py::make_tuple(py::ellipsis(), k)];
}

}  // namespace

Pose PoseArrays::at(std::size_t i) const { return Pose{x()[i], y()[i], deg_to_rad(phi_deg()[i])}; }

std::string element_name(const char* name, std::size_t flat, const std::vector<py::ssize_t>& shape) {
    if (shape.empty()) return name;
    std::vector<std::size_t> index(shape.size());
    for (std::size_t d = shape.size(); d-- > 0;) {
        const auto extent = static_cast<std::size_t>(shape[d]);
        index[d] = flat % extent;
        flat /= extent;
    }
    std::string text = std::string(name) + "[";
    for (std::size_t d = 0; d < index.size(); ++d) text += (d ? ", " : "") + std::to_string(index[d]);
    return text + "]";
}

PoseArrays pose_arrays(const py::object& x, const py::object& y, const py::object& phi_deg, const std::string& example) {
    if (y.is_none() != phi_deg.is_none()) {
        throw_invalid(y.is_none() ? "y" : "phi_deg",
                      "is missing: give x, y and phi_deg, or the poses as one (..., 3) array of (x, y, phi_deg) rows "
                      "with the mode by keyword (" + example + ")");
    }
    const bool rows = y.is_none();
    const py::object values[3] = {rows ? pose_column(x, 0) : x, rows ? pose_column(x, 1) : y,
                                  rows ? pose_column(x, 2) : phi_deg};
    const py::module_ np = py::module_::import("numpy");
    const char* names[3] = {"x", "y", "phi_deg"};
    py::list arrays;
    for (int k = 0; k < 3; ++k) {
        try {
            arrays.append(np.attr("asarray")(values[k], py::arg("dtype") = np.attr("float64")));
        } catch (py::error_already_set& e) {
            if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
            throw_invalid(names[k], "must be a number or an array of numbers (" + py::str(e.value()).cast<std::string>() + ")");
        }
    }
    py::object shaped;
    try {
        shaped = np.attr("broadcast_arrays")(*arrays);
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_ValueError)) throw;
        std::string shapes;
        for (int k = 0; k < 3; ++k)
            shapes += std::string(k ? ", " : "") + names[k] + " " + py::str(arrays[k].attr("shape")).cast<std::string>();
        throw_invalid("x, y, phi_deg", "shapes do not broadcast to one shape: " + shapes);
    }
    PoseArrays p;
    // asarray keeps a 0-d array 0-d (ascontiguousarray would make it 1-d): a scalar pose
    // gives scalar results.
    for (const py::handle a : shaped) p.arrays.push_back(DoubleArray::ensure(np.attr("asarray")(a, py::arg("order") = "C")));
    p.shape.assign(p.arrays[0].shape(), p.arrays[0].shape() + p.arrays[0].ndim());
    p.n = static_cast<std::size_t>(p.arrays[0].size());
    for (int k = 0; k < 3; ++k) {
        const double* v = p.arrays[static_cast<std::size_t>(k)].data();
        const double* bad = std::find_if(v, v + p.n, [](double value) { return !std::isfinite(value); });
        if (bad != v + p.n) {
            throw_invalid(element_name(names[k], static_cast<std::size_t>(bad - v), p.shape),
                          "must be a finite number, got " + number_text(*bad));
        }
    }
    return p;
}

}  // namespace vam::python
