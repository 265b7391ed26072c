#include "indices.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>

#include "convert.hpp"
#include "mechanism.hpp"
#include "pose_arrays.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/base/parallel.hpp"

namespace vam::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Below this many poses a second thread costs more than it saves (measured: starting
// one is ~50 us, a pose ~0.3 us in all eight modes).
constexpr std::size_t kPosesPerThread = 20000;
constexpr std::size_t kMaxThreads = 64;

struct Inputs {
    const double* x;
    const double* y;
    const double* phi_deg;
    std::size_t n;
};

struct Outputs {
    std::uint8_t* reachable;  // per pose
    std::uint8_t* within_limits;   // per pose; null without joint limits and scene
    std::uint8_t* collision_free;
    double* inv_kappa;        // per pose, times 8 when every mode is asked for
    double* psi_deg;
    std::uint8_t* valid;
    double* static_torque_ratio;  // null without a torque limit in the geometry
};

// The CLI's evaluation of a row (apps/vam/cmd_indices.cpp): one ModeEvaluator call
// gives all eight modes; an unreachable pose has the worst values (inv_kappa 0, psi 90).
void evaluate_range(const ModeEvaluator& evaluator, const Inputs& in, int mode, const Outputs& out,
                    std::size_t begin, std::size_t end) {
    PoseEvaluation e;
    const int first = mode == 0 ? 1 : mode;
    const int last = mode == 0 ? 8 : mode;
    const std::size_t width = static_cast<std::size_t>(last - first + 1);
    for (std::size_t i = begin; i < end; ++i) {
        evaluator.evaluate(Pose{in.x[i], in.y[i], deg_to_rad(in.phi_deg[i])}, e);
        out.reachable[i] = e.reachable ? 1 : 0;
        if (out.within_limits) {
            out.within_limits[i] = e.within_limits ? 1 : 0;
            out.collision_free[i] = e.collision_free ? 1 : 0;
        }
        for (int n = first; n <= last; ++n) {
            const ModeIndices& m = e.modes[static_cast<std::size_t>(n - 1)];
            const std::size_t k = i * width + static_cast<std::size_t>(n - first);
            out.inv_kappa[k] = m.inv_kappa;
            out.psi_deg[k] = m.psi_deg();
            out.valid[k] = m.valid ? 1 : 0;
            // NaN marks where no static torques exist (unreachable, singular), the CLI's empty field.
            if (out.static_torque_ratio) {
                out.static_torque_ratio[k] = std::isfinite(m.static_torque_ratio)
                                                 ? m.static_torque_ratio
                                                 : std::numeric_limits<double>::quiet_NaN();
            }
        }
    }
}

py::dict indices(const PyMechanism& self, const py::object& x, const py::object& y, const py::object& phi_deg,
                 int mode, const std::string& index, double length, const py::object& scene, double min_inv_kappa,
                 double max_psi, int threads) {
    if (mode < 0 || mode > 8) throw_invalid("mode", "must be 1 to 8, or 0 for all eight, got " + std::to_string(mode));
    if (threads < 0) throw_invalid("threads", "must be 0 (automatic) or a positive number, got " + std::to_string(threads));
    const ModeEvaluator evaluator(self.model(), index_options_from(index, length), thresholds_from(min_inv_kappa, max_psi),
                                  scene_from(scene));
    const bool feasibility = evaluator.feasibility() != nullptr;  // joint limits or a scene
    const bool torque = evaluator.torque_limit() != nullptr;      // a torque limit in the geometry

    const PoseArrays poses = pose_arrays(x, y, phi_deg, "mech.indices(poses, mode=1)");
    const std::vector<py::ssize_t>& shape = poses.shape;
    const Inputs in{poses.x(), poses.y(), poses.phi_deg(), poses.n};

    std::vector<py::ssize_t> mode_shape = shape;
    if (mode == 0) mode_shape.push_back(8);
    py::array_t<bool> reachable(shape);
    py::array_t<double> inv_kappa(mode_shape), psi(mode_shape);
    py::array_t<bool> valid(mode_shape);
    py::array_t<double> ratio(torque ? mode_shape : std::vector<py::ssize_t>{0});
    py::array_t<bool> within_limits(feasibility ? shape : std::vector<py::ssize_t>{0});
    py::array_t<bool> collision_free(feasibility ? shape : std::vector<py::ssize_t>{0});
    auto bytes = [](py::array_t<bool>& a) { return reinterpret_cast<std::uint8_t*>(a.mutable_data()); };
    const Outputs out{bytes(reachable), feasibility ? bytes(within_limits) : nullptr,
                      feasibility ? bytes(collision_free) : nullptr, inv_kappa.mutable_data(), psi.mutable_data(),
                      bytes(valid), torque ? ratio.mutable_data() : nullptr};
    {
        py::gil_scoped_release release;
        std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads)
                                          : std::min<std::size_t>(2, std::max(1u, std::thread::hardware_concurrency()));
        workers = std::max<std::size_t>(1, std::min(workers, kMaxThreads));
        parallel_for_ranges(in.n, static_cast<int>(workers), kPosesPerThread,
                            [&](std::size_t begin, std::size_t end, int) {
                                evaluate_range(evaluator, in, mode, out, begin, end);
                            });
    }
    py::dict result;
    result["reachable"] = reachable;
    result["inv_kappa"] = inv_kappa;
    result["psi_deg"] = psi;
    result["valid"] = valid;
    if (feasibility) {
        result["within_limits"] = within_limits;
        result["collision_free"] = collision_free;
    }
    if (torque) result["static_torque_ratio"] = ratio;
    return result;
}

}  // namespace

void bind_indices(py::module_&, py::class_<PyMechanism>& mechanism) {
    mechanism.def("indices", &indices, py::arg("x"), py::arg("y") = py::none(), py::arg("phi_deg") = py::none(), py::arg("mode") = 0,
                  py::arg("index") = "J", py::arg("length") = 0.0, py::arg("scene") = py::none(), py::kw_only(),
                  py::arg("min_inv_kappa") = 0.15, py::arg("max_psi") = 75.0, py::arg("threads") = 0,
                  R"doc(Kinetostatic indices of poses, vectorised (docs/conventions.md sections 3 and 9).

x, y, phi_deg: numbers or arrays that broadcast to one shape (phi in degrees); or the
    poses as one (..., 3) array of (x, y, phi_deg) rows in x, y and phi_deg left out
    (mech.indices(poses, mode=1)).
mode: 1-8 for one actuating mode (numbered as the paper's Table 1), or 0 for all
    eight, which adds a last axis of 8 (modes 1..8) to the per-mode arrays.
index: "J" (the kinematic Jacobian, default) or "A" (the direct Jacobian).
length: normalising length of the index; 0 picks its default (rho for J, 8 for A).
scene: None, a scene file path or a dict in its form (docs/conventions.md section 7): obstacles,
    link and platform widths, clearance, layers, self-interference.
min_inv_kappa, max_psi: the validity thresholds (kappa_F^-1 > 0.15, psi < 75 deg).
threads: 0 splits inputs of 40000 poses or more over two threads; n > 0 uses up
    to n (at most one per 20000 poses). The results do not depend on it.

Returns a dict of numpy arrays keyed like the columns of `vam indices`:
reachable (bool, the input's shape), inv_kappa, psi_deg (float64) and valid (bool),
per mode; with joint limits in the geometry or a scene, also within_limits and
collision_free (bool, the input's shape), and valid includes them. An unreachable pose has inv_kappa 0 and psi_deg 90, never NaN. The work is
done in C++ with the GIL released, all eight modes in one evaluation per pose.
Raises ValueError naming the bad value (a non-finite coordinate, a mode outside
0-8, shapes that do not broadcast, a bad index, threshold or scene).)doc");
}

}  // namespace vam::python
