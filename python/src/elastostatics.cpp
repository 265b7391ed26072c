#include "elastostatics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>

#include "convert.hpp"
#include "pose_arrays.hpp"
#include "vam/elastostatics/compliance.hpp"
#include "vam/base/error.hpp"
#include "vam/base/parallel.hpp"

namespace py = pybind11;

namespace vam::python {
namespace {

// Below this many poses a second thread costs more than it saves (starting one is
// about 50 us, a pose about 0.3 us in all eight modes).
constexpr std::size_t kElasticPosesPerThread = 20000;
constexpr std::size_t kMaxElasticThreads = 64;

/// The mechanism's elastostatic model; invalid input when its geometry has none.
ElastostaticModel elastic_model(const PyMechanism& self, const char* function) {
    if (!self.model().geometry().elastostatics) {
        throw_invalid("geometry", std::string(function) +
                                      " needs an elastostatics object in the geometry (docs/elastostatics.md); "
                                      "this mechanism's geometry has none");
    }
    return ElastostaticModel(self.model());
}

void check_elastic_mode(int mode) {
    if (mode < 0 || mode > 8) throw_invalid("mode", "must be 1 to 8, or 0 for all eight, got " + std::to_string(mode));
}

Eigen::Vector3d wrench_of(const py::object& wrench) {
    std::vector<double> w;
    bool numbers = true;
    try {
        for (const py::handle item : wrench) w.push_back(item.cast<double>());
    } catch (const py::error_already_set&) {
        numbers = false;
    } catch (const py::cast_error&) {
        numbers = false;
    }
    if (!numbers || w.size() != 3) {
        throw_invalid("wrench", "must be (fx, fy, mz), three numbers (N, N m), got " +
                                    py::repr(wrench).cast<std::string>());
    }
    static const char* const parts[3] = {"wrench[0] (fx)", "wrench[1] (fy)", "wrench[2] (mz)"};
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(w[static_cast<std::size_t>(k)]))
            throw_invalid(parts[k], "must be a finite number, got " + number_text(w[static_cast<std::size_t>(k)]));
    }
    return Eigen::Vector3d(w[0], w[1], w[2]);
}

/// Runs `body(model, data, pose, i)` over the poses on the threads asked for, the GIL released.
template <class F>
void for_each_elastic_pose(const ElastostaticModel& model, const PoseArrays& poses, int threads, F&& body) {
    py::gil_scoped_release release;
    std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads)
                                      : std::min<std::size_t>(2, std::max(1u, std::thread::hardware_concurrency()));
    workers = std::max<std::size_t>(1, std::min(workers, kMaxElasticThreads));
    parallel_for_ranges(poses.n, static_cast<int>(workers), kElasticPosesPerThread,
                        [&](std::size_t begin, std::size_t end, int) {
                            ElastostaticData data;
                            for (std::size_t i = begin; i < end; ++i) body(model, data, poses.at(i), i);
                        });
}

void check_threads(int threads) {
    if (threads < 0) throw_invalid("threads", "must be 0 (automatic) or a positive number, got " + std::to_string(threads));
}

py::array_t<double> compliance_of(const PyMechanism& self, const py::object& x, const py::object& y,
                                  const py::object& phi_deg, int mode, int threads) {
    check_elastic_mode(mode);
    check_threads(threads);
    const ElastostaticModel model = elastic_model(self, "compliance");
    const PoseArrays poses = pose_arrays(x, y, phi_deg, "mech.compliance(poses, mode=1)");
    std::vector<py::ssize_t> shape = poses.shape;
    if (mode == 0) shape.push_back(8);
    shape.push_back(3);
    shape.push_back(3);
    py::array_t<double> out(shape);
    double* o = out.mutable_data();
    const std::size_t width = mode == 0 ? 8 : 1;
    auto write = [o](std::size_t k, const ModeCompliance& c) {
        // Row-major 3x3: C[..., r, s].
        for (int r = 0; r < 3; ++r)
            for (int s = 0; s < 3; ++s) o[9 * k + static_cast<std::size_t>(3 * r + s)] = c.matrix(r, s);
    };
    for_each_elastic_pose(model, poses, threads, [&](const ElastostaticModel& m, ElastostaticData& data, const Pose& pose, std::size_t i) {
        if (mode == 0) {
            const std::array<ModeCompliance, 8>& all = compliances(m, data, pose);
            for (std::size_t n = 0; n < 8; ++n) write(i * width + n, all[n]);
        } else {
            write(i, compliance(m, data, pose, ActuatingMode::from_number(mode)));
        }
    });
    return out;
}

py::array_t<double> deflection_of(const PyMechanism& self, const py::object& x, const py::object& y,
                                  const py::object& phi_deg, int mode, const py::object& wrench, int threads) {
    check_elastic_mode(mode);
    check_threads(threads);
    const Eigen::Vector3d w = wrench_of(wrench);
    const ElastostaticModel model = elastic_model(self, "deflection");
    const PoseArrays poses = pose_arrays(x, y, phi_deg, "mech.deflection(poses, mode=1, wrench=w)");
    std::vector<py::ssize_t> shape = poses.shape;
    if (mode == 0) shape.push_back(8);
    shape.push_back(3);
    py::array_t<double> out(shape);
    double* o = out.mutable_data();
    const std::size_t width = mode == 0 ? 8 : 1;
    auto write = [o](std::size_t k, const ModeDeflection& d) {
        for (int r = 0; r < 3; ++r) o[3 * k + static_cast<std::size_t>(r)] = d.displacement[r];
    };
    for_each_elastic_pose(model, poses, threads, [&](const ElastostaticModel& m, ElastostaticData& data, const Pose& pose, std::size_t i) {
        if (mode == 0) {
            const std::array<ModeDeflection, 8>& all = deflections(m, data, pose, w);
            for (std::size_t n = 0; n < 8; ++n) write(i * width + n, all[n]);
        } else {
            write(i, deflection(m, data, pose, ActuatingMode::from_number(mode), w));
        }
    });
    return out;
}

}  // namespace

void bind_elastostatics(py::module_&, py::class_<PyMechanism>& mechanism) {
    mechanism.def("compliance", &compliance_of, py::arg("x"), py::arg("y") = py::none(), py::arg("phi_deg") = py::none(), py::arg("mode") = 0,
                  py::kw_only(), py::arg("threads") = 0,
                  R"doc(The compliance matrix C of the platform, vectorised (docs/elastostatics.md).

x, y, phi_deg: numbers or arrays that broadcast to one shape (geometry units, degrees);
    or the poses as one (..., 3) array in x, y and phi_deg left out.
mode: 1-8 for one actuating mode, or 0 (default) for all eight, which adds an axis of
    8 (modes 1..8) before the matrix.
Returns C in SI, shape (..., 3, 3) or (..., 8, 3, 3): d = C w for a wrench
w = (fx, fy, mz) in N and N m at P and the deflection d = (dx, dy, dphi) in m and rad.
C is symmetric positive semidefinite; every entry is +inf where C is unbounded (an
unreachable pose, a parallel singularity of the mode), never NaN.
The geometry needs an elastostatics object, else ValueError.
threads: worker threads (0: automatic).)doc");
    mechanism.def("deflection", &deflection_of, py::arg("x"), py::arg("y"), py::arg("phi_deg"), py::arg("mode"),
                  py::arg("wrench"), py::kw_only(), py::arg("threads") = 0,
                  R"doc(The deflection d = C w of P under a static wrench, vectorised (docs/elastostatics.md).

x, y, phi_deg: as for compliance(); mode: 1-8, or 0 for all eight (an axis of 8).
wrench: (fx, fy, mz) on the platform at P, N and N m, base frame.
Returns d = (dx, dy, dphi) in m, m and rad, shape (..., 3) or (..., 8, 3); +inf where C
is unbounded. `vam indices --process-wrench` writes the same in geometry units and
degrees.
threads: worker threads (0: automatic).)doc");
}

}  // namespace vam::python
