// The Python module `vam` (docs/conventions.md section 9): the library's model, indices, planner and
// workspace analysis over numpy arrays. Invalid input raises ValueError with the
// message the `vam` program prints after "vam: invalid input: "; any other failure
// raises RuntimeError.

#include <pybind11/pybind11.h>

#include "vam/render/palette.hpp"
#include "convert.hpp"
#include "dynamics.hpp"
#include "elastostatics.hpp"
#include "forward.hpp"
#include "indices.hpp"
#include "mechanism.hpp"
#include "vam/base/error.hpp"
#include "workspace.hpp"
#ifdef VAM_HAVE_PLANNER
#include "plan.hpp"
#endif

namespace py = pybind11;
using vam::python::PyMechanism;

PYBIND11_MODULE(vam, m) {
    m.doc() = R"doc(Kinetostatic analysis and mode-switching motion planning of the planar 3-RRR
variable actuated mechanism (VAM), over numpy arrays.

Each leg of the mechanism is driven either at its first joint (alpha_i) or, through
a parallelogram, at its second (delta_i): eight actuating modes, numbered 1-8 as in
the paper's Table 1. Angles are in degrees.

    import vam
    mech = vam.Mechanism()                 # the paper's mechanism, or a geometry file / dict
    r = mech.indices(x, y, phi_deg)        # all eight modes at once: arrays (..., 8)
    plan = vam.plan((4.2, 0.25, 10), (7.65, 3.6, 10), iterations=2000)
    tables = mech.workspace_tables(grid=201)   # Tables 2 and 3, maps of Figures 3-4

Invalid input raises ValueError with the message the `vam` program prints;
any other failure raises RuntimeError. Computations release the GIL.)doc";

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const vam::Error& e) {
            if (e.kind() == vam::Error::Kind::InvalidInput) {
                PyErr_SetString(PyExc_ValueError, e.what());
            } else {
                PyErr_SetString(PyExc_RuntimeError, e.what());
            }
        }
    });

    py::class_<PyMechanism> mechanism(m, "Mechanism", R"doc(A validated, immutable model of the mechanism.

Mechanism(geometry=None): None is the paper's mechanism (base side 10, platform side
5, links 3, working mode +++, relative drive); otherwise a geometry file path or a
dict in that file's form (docs/conventions.md section 1), e.g.
    vam.Mechanism({"distal_lengths": [3.2, 3.2, 3.2], "drive": "parallelogram"})
Every key is optional; an unknown key or an impossible value raises ValueError
naming it.)doc");
    mechanism.def(py::init([](const py::object& geometry) { return PyMechanism(vam::python::mechanism_from(geometry)); }),
                  py::arg("geometry") = py::none());
    mechanism.def_property_readonly(
        "geometry", [](const PyMechanism& self) { return py::module_::import("json").attr("loads")(self.model().geometry().to_json()); },
        "The complete geometry as a dict in the geometry file's form (defaults filled in).");
    mechanism.def_property_readonly(
        "rho", [](const PyMechanism& self) { return self.model().characteristic_length(); },
        "rho: the mean distance from P to the platform joints C_i; the J index's default "
        "normalising length and the metric's angle scale (5/sqrt(3) for the paper's platform).");
    mechanism.def(
        "reachable_box",
        [](const PyMechanism& self, const py::object& phi_deg) {
            if (phi_deg.is_none()) {
                const vam::Box2 b = self.model().reachable_box();
                return py::make_tuple(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y());
            }
            const double phi = phi_deg.cast<double>();
            vam::require_finite("phi_deg", phi);
            const vam::Box2 b = self.model().reachable_box(vam::deg_to_rad(phi));
            return py::make_tuple(b.lo.x(), b.lo.y(), b.hi.x(), b.hi.y());
        },
        py::arg("phi_deg") = py::none(),
        "(x_lo, y_lo, x_hi, y_hi): a box containing every reachable position of P at the orientation "
        "phi_deg, or at any orientation when it is None.");
    mechanism.def("__repr__", [](const PyMechanism& self) {
        return "vam.Mechanism(" + py::repr(py::module_::import("json").attr("loads")(self.model().geometry().to_json())).cast<std::string>() + ")";
    });

    vam::python::register_warnings(m);
    vam::python::bind_indices(m, mechanism);
    vam::python::bind_dynamics(m, mechanism);
    vam::python::bind_elastostatics(m, mechanism);
    vam::python::bind_workspace(m, mechanism);
    vam::python::bind_forward(m, mechanism);
#ifdef VAM_HAVE_PLANNER
    vam::python::bind_plan(m);
    vam::python::bind_roadmap(m);
#endif
    m.attr("__version__") = VAM_VERSION;
    // The colour of each actuating mode (index: mode - 1) in every picture the program
    // draws (plan.svg, the scene maps, the animation), for plots that sit beside them.
    py::list colours;
    for (const char* c : vam::kModeColours) colours.append(c);
    m.attr("mode_colours") = py::tuple(colours);
    m.def(
        "actuating_modes",
        [] {
            py::list modes;
            for (const vam::ActuatingMode& mode : vam::all_actuating_modes()) {
                py::list drives;
                for (const vam::Actuation a : mode.driven_joints()) drives.append(vam::to_string(a));
                py::dict d;
                d["mode"] = mode.number();
                d["drives"] = drives;
                d["active_joints"] = mode.active_joints();
                d["colour"] = vam::mode_colour(mode);
                modes.append(d);
            }
            return modes;
        },
        R"doc(The paper's Table 1: one dict per actuating mode 1-8, in order, with
"mode" (its number), "drives" (the joint each leg drives, legs 1-3: "alpha" the first
joint, "delta" the second through the parallelogram), "active_joints" (e.g.
"(alpha1, alpha2, delta3)") and "colour" (its colour in every picture, vam.mode_colours).)doc");
}
