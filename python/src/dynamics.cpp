#include "dynamics.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "convert.hpp"
#include "vam/dynamics/dynamics.hpp"
#include "vam/base/error.hpp"

namespace py = pybind11;

namespace vam::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The largest rate (velocity or acceleration, geometry units or degrees per second) and
// payload component taken, as the program's --payload bound.
constexpr double kMaxRate = 1e9;

constexpr const char* kNames[9] = {"x", "y", "phi_deg", "xd", "yd", "phid_deg_s", "xdd", "ydd", "phidd_deg_s2"};

// The nine inputs broadcast to one shape, as C-contiguous float64 arrays, every value finite.
std::vector<Array> broadcast_states(const std::array<py::object, 9>& values) {
    const py::module_ np = py::module_::import("numpy");
    py::list arrays;
    for (int k = 0; k < 9; ++k) {
        try {
            arrays.append(np.attr("asarray")(values[k], py::arg("dtype") = np.attr("float64")));
        } catch (py::error_already_set& e) {
            if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
            throw_invalid(kNames[k], "must be a number or an array of numbers");
        }
    }
    py::object shaped;
    try {
        shaped = np.attr("broadcast_arrays")(*arrays);
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_ValueError)) throw;
        throw_invalid("x, y, phi_deg, xd, ...", "shapes do not broadcast to one shape");
    }
    std::vector<Array> out;
    for (const py::handle a : shaped) out.push_back(Array::ensure(np.attr("asarray")(a, py::arg("order") = "C")));
    for (int k = 0; k < 9; ++k) {
        const double* v = out[k].data();
        for (py::ssize_t i = 0; i < out[k].size(); ++i) {
            if (!std::isfinite(v[i])) throw_invalid(kNames[k], "must be finite, got " + number_text(v[i]));
            // A rate's square enters the torques: beyond the bound they would overflow.
            if (k >= 3 && std::fabs(v[i]) > kMaxRate) {
                throw_invalid(kNames[k], "magnitude above the bound 1e+09 (its square must stay finite in the torques), got " +
                                             number_text(v[i]));
            }
        }
    }
    return out;
}

const char* status_name(DynamicsStatus s) {
    switch (s) {
        case DynamicsStatus::Ok: return "ok";
        case DynamicsStatus::Unreachable: return "unreachable";
        case DynamicsStatus::SerialSingularity: return "serial_singularity";
        case DynamicsStatus::ParallelSingularity: return "parallel_singularity";
    }
    return "unknown";
}

py::dict inverse_dynamics(const PyMechanism& self, const py::object& x, const py::object& y, const py::object& phi_deg,
                          const py::object& xd, const py::object& yd, const py::object& phid, const py::object& xdd,
                          const py::object& ydd, const py::object& phidd, int mode, const py::object& payload) {
    if (mode < 1 || mode > 8) throw_invalid("mode", "must be 1 to 8, got " + std::to_string(mode));
    Eigen::Vector3d wrench = Eigen::Vector3d::Zero();
    if (!payload.is_none()) {
        std::vector<double> w;
        try {
            for (const py::handle item : payload) w.push_back(item.cast<double>());
        } catch (const py::error_already_set&) {
            w.clear();
        } catch (const py::cast_error&) {
            w.clear();
        }
        if (w.size() != 3) throw_invalid("payload", "must be (fx, fy, mz), three numbers");
        for (int k = 0; k < 3; ++k) {
            require_finite("payload[" + std::to_string(k) + "]", w[k]);
            if (std::fabs(w[k]) > kMaxRate)
                throw_invalid("payload[" + std::to_string(k) + "]", "magnitude above the bound 1e+09, got " + number_text(w[k]));
        }
        wrench = Eigen::Vector3d(w[0], w[1], w[2]);
    }
    const std::vector<Array> a = broadcast_states({x, y, phi_deg, xd, yd, phid, xdd, ydd, phidd});
    const std::vector<py::ssize_t> shape(a[0].shape(), a[0].shape() + a[0].ndim());
    std::vector<py::ssize_t> tshape = shape;
    tshape.push_back(3);
    py::array_t<double> torque(tshape);
    const DynamicsModel model(self.model());
    DynamicsData data;
    const double u = model.length_unit();
    const auto n = static_cast<std::size_t>(a[0].size());
    double* out = torque.mutable_data();
    std::vector<const double*> v(9);
    for (int k = 0; k < 9; ++k) v[k] = a[k].data();
    py::list names;
    for (std::size_t i = 0; i < n; ++i) {
        // Geometry units and degrees in, SI inside (docs/dynamics.md).
        const Pose pose{v[0][i], v[1][i], deg_to_rad(v[2][i])};
        const Eigen::Vector3d twist(v[3][i] * u, v[4][i] * u, deg_to_rad(v[5][i]));
        const Eigen::Vector3d accel(v[6][i] * u, v[7][i] * u, deg_to_rad(v[8][i]));
        const ModeTorques& t = vam::inverse_dynamics(model, data, pose, twist, accel, wrench)[mode - 1];
        for (int k = 0; k < 3; ++k) out[3 * i + k] = t.torque[k];
        names.append(py::str(status_name(t.status)));
    }
    py::dict d;
    d["torque"] = torque;
    py::tuple dims(shape.size());
    for (std::size_t k = 0; k < shape.size(); ++k) dims[k] = py::int_(shape[k]);
    d["status"] = py::module_::import("numpy").attr("array")(names, py::arg("dtype") = "U20").attr("reshape")(dims);
    return d;
}

}  // namespace

void bind_dynamics(py::module_&, py::class_<PyMechanism>& mechanism) {
    mechanism.def("inverse_dynamics", &inverse_dynamics, py::arg("x"), py::arg("y"), py::arg("phi_deg"), py::arg("xd"),
                  py::arg("yd"), py::arg("phid_deg_s"), py::arg("xdd"), py::arg("ydd"), py::arg("phidd_deg_s2"),
                  py::kw_only(), py::arg("mode"), py::arg("payload") = py::none(),
                  R"doc(Torques of the actuated coordinates in one mode, vectorised (docs/dynamics.md).

The state is the pose (geometry units, degrees), its velocity and its acceleration
(geometry units per second and per second squared, degrees), as the trajectory CSV's
columns; every argument broadcasts. payload: the wrench (fx, fy, mz) the platform
delivers, N and N m. Returns {"torque": (..., 3) N m, "status": "ok", "unreachable",
"serial_singularity" or "parallel_singularity"}; the torque is 0 unless "ok".)doc");
}

}  // namespace vam::python
