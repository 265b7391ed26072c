// vam.forward_kinematics, Mechanism.forward_kinematics and Mechanism.track_forward: the
// poses that give readings of the actuated joints (docs/forward-kinematics.md,
// "Python"), the vectorised call over numpy arrays with the GIL released.

#include "forward.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>

#include "convert.hpp"
#include "mechanism.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/base/parallel.hpp"
#include "vam/requests/values.hpp"

namespace vam::python {
namespace {

using ForwardArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Below this many readings a second thread costs more than it saves (a reading takes
// about 2.5 us, starting a thread about 50 us).
constexpr std::size_t kReadingsPerThread = 5000;

/// The options of the "forward" command given as keyword arguments, read by the table.
requests::OptionValues forward_values(const py::object& working_mode, const py::object& start) {
    requests::OptionValues values("forward", requests::Spelling::Python, false, true);
    if (!working_mode.is_none()) values.set("working_mode", json_value(working_mode, "working_mode"));
    if (!start.is_none()) values.set("start", json_value(start, "start"));
    return values;
}

ForwardOptions forward_options(const requests::OptionValues& values) {
    ForwardOptions o;
    const std::string wm = values.text("working_mode");
    if (!wm.empty()) o.working_mode = WorkingMode::parse(wm);
    return o;
}

/// An actuating mode number from a Python integer (bool and floats refused); `what`
/// names it.
int mode_number(const py::handle& value, const std::string& what) {
    if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr())) {
        throw_invalid(what, "must be an actuating mode 1 to 8 (an integer), got " + py::repr(value).cast<std::string>());
    }
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!index) throw py::error_already_set();
    int overflow = 0;
    const long long n = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow != 0 || n < 1 || n > 8) {
        throw_invalid(what, "must be an actuating mode 1 to 8 (Table 1), got " + py::str(index).cast<std::string>());
    }
    return static_cast<int>(n);
}

ForwardArray float_array(const py::handle& value, const std::string& what) {
    const py::module_ np = py::module_::import("numpy");
    try {
        return ForwardArray::ensure(np.attr("ascontiguousarray")(value, py::arg("dtype") = np.attr("float64")));
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
        throw_invalid(what, "must be numbers (" + py::str(e.value()).cast<std::string>() + ")");
    }
}

/// numpy's '<U3' array of working modes ("+-+"), one per solution.
py::array working_mode_array(const std::vector<const ForwardSolution*>& solutions) {
    const py::dtype dtype("<U3");
    py::array out(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(solutions.size())});
    auto* chars = static_cast<std::uint32_t*>(out.mutable_data());
    for (std::size_t k = 0; k < solutions.size(); ++k) {
        for (int i = 0; i < 3; ++i) chars[3 * k + i] = solutions[k]->working_mode.sign[i] > 0 ? '+' : '-';
    }
    return out;
}

/// The dict of the solutions: x, y, phi_deg, working_mode, inv_kappa, psi_deg and
/// parallel_singularity, one entry per solution.
py::dict solution_dict(const std::vector<const ForwardSolution*>& solutions) {
    const auto n = static_cast<py::ssize_t>(solutions.size());
    py::array_t<double> x(n), y(n), phi(n), inv_kappa(n), psi(n), parallel(n);
    double *px = x.mutable_data(), *py_ = y.mutable_data(), *pphi = phi.mutable_data(),
           *pk = inv_kappa.mutable_data(), *ppsi = psi.mutable_data(), *ppar = parallel.mutable_data();
    for (std::size_t k = 0; k < solutions.size(); ++k) {
        const ForwardSolution& s = *solutions[k];
        px[k] = s.pose.x;
        py_[k] = s.pose.y;
        pphi[k] = rad_to_deg(s.pose.phi);
        pk[k] = s.inv_kappa;
        ppsi[k] = s.psi_deg;
        ppar[k] = s.parallel_singularity;
    }
    py::dict d;
    d["x"] = x;
    d["y"] = y;
    d["phi_deg"] = phi;
    d["working_mode"] = working_mode_array(solutions);
    d["inv_kappa"] = inv_kappa;
    d["psi_deg"] = psi;
    d["parallel_singularity"] = parallel;
    return d;
}

/// modes (N,) and q (N, 3) in degrees as readings; errors name "modes[k]" and "q[k, i]".
std::vector<Reading> readings_of(const py::object& modes, const py::object& q) {
    const py::module_ np = py::module_::import("numpy");
    const py::array m = np.attr("asarray")(modes);
    if (m.ndim() != 1) throw_invalid("modes", "must be a sequence of actuating modes, shape (N,), got shape " +
                                                  py::str(m.attr("shape")).cast<std::string>());
    const ForwardArray qa = float_array(q, "q");
    const auto n = static_cast<std::size_t>(m.shape(0));
    if (qa.ndim() != 2 || qa.shape(1) != 3 || static_cast<std::size_t>(qa.shape(0)) != n) {
        throw_invalid("q", "must have the shape (N, 3) with N = len(modes) = " + std::to_string(n) + ", got shape " +
                               py::str(qa.attr("shape")).cast<std::string>());
    }
    // Integer arrays are read directly; any other kind is checked element by element.
    std::vector<int> numbers(n);
    if (py::str(m.dtype().attr("kind")).cast<std::string>().find_first_of("iu") == 0) {
        const py::array_t<long long, py::array::c_style | py::array::forcecast> mi(m);
        for (std::size_t k = 0; k < n; ++k) {
            const long long v = mi.data()[k];
            if (v < 1 || v > 8) {
                throw_invalid("modes[" + std::to_string(k) + "]",
                              "must be an actuating mode 1 to 8 (Table 1), got " + std::to_string(v));
            }
            numbers[k] = static_cast<int>(v);
        }
    } else if (py::str(m.dtype().attr("kind")).cast<std::string>() == "f") {  // whole numbers only
        const ForwardArray mf = float_array(m, "modes");
        for (std::size_t k = 0; k < n; ++k) {
            const double v = mf.data()[k];
            if (!(v >= 1 && v <= 8 && v == std::floor(v))) {
                throw_invalid("modes[" + std::to_string(k) + "]",
                              "must be an actuating mode 1 to 8 (Table 1), got " + number_text(v));
            }
            numbers[k] = static_cast<int>(v);
        }
    } else {
        for (std::size_t k = 0; k < n; ++k) numbers[k] = mode_number(m[py::int_(k)], "modes[" + std::to_string(k) + "]");
    }
    std::vector<Reading> readings(n);
    const double* d = qa.data();
    for (std::size_t k = 0; k < n; ++k) {
        std::array<double, 3> v{};
        for (int i = 0; i < 3; ++i) {
            const double deg = d[3 * k + static_cast<std::size_t>(i)];
            if (!std::isfinite(deg)) {
                throw_invalid("q[" + std::to_string(k) + ", " + std::to_string(i) + "]",
                              "must be a finite number, got " + number_text(deg));
            }
            v[static_cast<std::size_t>(i)] = deg_to_rad(deg);
        }
        readings[k] = Reading::from(numbers[k], v);
    }
    return readings;
}

py::dict forward_one(const py::object& mode, const py::object& q_deg, const py::object& geometry,
                     const py::object& working_mode) {
    const Mechanism mechanism = mechanism_from(geometry);
    const ForwardOptions options = forward_options(forward_values(working_mode, py::none()));
    const int number = mode_number(mode, "mode");
    const ForwardArray q = float_array(q_deg, "q_deg");
    if (q.ndim() != 1 || q.shape(0) != 3) {
        throw_invalid("q_deg", "must be three numbers q1, q2, q3 in degrees, got shape " +
                                   py::str(q.attr("shape")).cast<std::string>());
    }
    std::array<double, 3> v{};
    for (int i = 0; i < 3; ++i) {
        const double deg = q.data()[i];
        if (!std::isfinite(deg)) {
            throw_invalid("q_deg[" + std::to_string(i) + "]", "must be a finite number, got " + number_text(deg));
        }
        v[static_cast<std::size_t>(i)] = deg_to_rad(deg);
    }
    ForwardResult r;
    {
        py::gil_scoped_release release;
        r = forward_kinematics(mechanism, Reading::from(number, v), options);
    }
    std::vector<const ForwardSolution*> solutions;
    for (const ForwardSolution& s : r.solutions) solutions.push_back(&s);
    py::dict d = solution_dict(solutions);
    d["near_singularity"] = r.near_singularity;
    return d;
}

/// One worker's solutions of a contiguous range of readings, column by column. Each
/// column is reserved for six solutions a reading, the most there are: that is address
/// space only (a page is touched when written), so the columns never move as they grow
/// and their memory is written once here and once into the arrays returned.
struct ForwardColumns {
    std::size_t begin = 0;
    std::vector<double> x, y, phi_deg, inv_kappa, psi_deg, parallel;
    std::vector<std::uint8_t> minus;  ///< bit i set: leg i in the '-' branch
    std::vector<std::uint8_t> near;   ///< the reading's flag, per solution
    std::vector<std::uint32_t> counts;  ///< solutions per reading

    void solve(const Mechanism& mechanism, const std::vector<Reading>& readings, const ForwardOptions& options,
               std::size_t from, std::size_t to) {
        begin = from;
        const std::size_t most = ForwardSolutions::kMaxSolutions * (to - from);
        for (auto* c : {&x, &y, &phi_deg, &inv_kappa, &psi_deg, &parallel}) c->reserve(most);
        minus.reserve(most);
        near.reserve(most);
        counts.reserve(to - from);
        for (std::size_t k = from; k < to; ++k) {
            const ForwardResult r = forward_kinematics(mechanism, readings[k], options);
            for (const ForwardSolution& s : r.solutions) {
                x.push_back(s.pose.x);
                y.push_back(s.pose.y);
                phi_deg.push_back(rad_to_deg(s.pose.phi));
                inv_kappa.push_back(s.inv_kappa);
                psi_deg.push_back(s.psi_deg);
                parallel.push_back(s.parallel_singularity);
                std::uint8_t bits = 0;
                for (int i = 0; i < 3; ++i) bits |= static_cast<std::uint8_t>(s.working_mode.sign[i] < 0 ? 1u << i : 0u);
                minus.push_back(bits);
                near.push_back(r.near_singularity ? 1 : 0);
            }
            counts.push_back(static_cast<std::uint32_t>(r.solutions.size()));
        }
    }
};

py::dict forward_many(const PyMechanism& self, const py::object& modes, const py::object& q,
                      const py::object& working_mode, int threads) {
    if (threads < 0) throw_invalid("threads", "must be 0 (automatic) or a positive number, got " + std::to_string(threads));
    const ForwardOptions options = forward_options(forward_values(working_mode, py::none()));
    options.validate();
    const std::vector<Reading> readings = readings_of(modes, q);
    int workers = threads > 0 ? threads : static_cast<int>(std::min(2u, std::max(1u, std::thread::hardware_concurrency())));
    workers = std::max(1, std::min(workers, 256));
    // Each worker's ranges (one each, unless a thread could not be started), joined in
    // the order of the readings.
    std::vector<std::vector<ForwardColumns>> by_worker(static_cast<std::size_t>(workers));
    {
        py::gil_scoped_release release;
        parallel_for_ranges(readings.size(), workers, kReadingsPerThread, [&](std::size_t begin, std::size_t end, int w) {
            std::vector<ForwardColumns>& mine = by_worker[static_cast<std::size_t>(w)];
            mine.emplace_back();
            mine.back().solve(self.model(), readings, options, begin, end);
        });
    }
    std::vector<ForwardColumns> parts;
    for (std::vector<ForwardColumns>& w : by_worker)
        for (ForwardColumns& p : w) parts.push_back(std::move(p));
    std::sort(parts.begin(), parts.end(), [](const ForwardColumns& a, const ForwardColumns& b) { return a.begin < b.begin; });
    std::size_t total = 0;
    for (const ForwardColumns& p : parts) total += p.x.size();
    const auto n = static_cast<py::ssize_t>(total);
    py::array_t<double> x(n), y(n), phi(n), inv_kappa(n), psi(n), parallel(n);
    py::array_t<std::int64_t> row(n), offsets(static_cast<py::ssize_t>(readings.size() + 1));
    py::array_t<bool> near(n);
    py::array wm(py::dtype("<U3"), std::vector<py::ssize_t>{n});
    {
        py::gil_scoped_release release;
        double* columns[6] = {x.mutable_data(), y.mutable_data(), phi.mutable_data(), inv_kappa.mutable_data(),
                              psi.mutable_data(), parallel.mutable_data()};
        auto* chars = static_cast<std::uint32_t*>(wm.mutable_data());
        std::int64_t* prow = row.mutable_data();
        std::int64_t* poff = offsets.mutable_data();
        bool* pnear = near.mutable_data();
        std::size_t at = 0, reading = 0;
        poff[0] = 0;
        for (const ForwardColumns& p : parts) {
            const std::vector<double>* from[6] = {&p.x, &p.y, &p.phi_deg, &p.inv_kappa, &p.psi_deg, &p.parallel};
            for (int c = 0; c < 6; ++c) std::copy(from[c]->begin(), from[c]->end(), columns[c] + at);
            for (std::size_t j = 0; j < p.minus.size(); ++j) {
                for (int i = 0; i < 3; ++i) chars[3 * (at + j) + i] = ((p.minus[j] >> i) & 1u) ? '-' : '+';
                pnear[at + j] = p.near[j] != 0;
            }
            for (const std::uint32_t count : p.counts) {
                for (std::uint32_t j = 0; j < count; ++j) prow[at++] = static_cast<std::int64_t>(reading);
                ++reading;
                poff[reading] = static_cast<std::int64_t>(at);
            }
        }
    }
    py::dict d;
    d["x"] = x;
    d["y"] = y;
    d["phi_deg"] = phi;
    d["working_mode"] = wm;
    d["inv_kappa"] = inv_kappa;
    d["psi_deg"] = psi;
    d["parallel_singularity"] = parallel;
    d["row"] = row;
    d["near_singularity"] = near;
    d["offsets"] = offsets;
    return d;
}

py::dict track(const PyMechanism& self, const py::object& modes, const py::object& q, const py::object& start,
               const py::object& working_mode) {
    const requests::OptionValues values = forward_values(working_mode, start);
    const std::optional<Pose> start_pose = values.pose("start");
    if (!start_pose) throw_invalid("start", "must be the pose (x, y, phi_deg) of the first reading, got None");
    TrackingOptions tracking;
    tracking.forward = forward_options(values);
    const std::vector<Reading> readings = readings_of(modes, q);
    if (readings.empty()) throw_invalid("modes", "has no reading: tracking starts from the first");
    TrackingResult t;
    {
        py::gil_scoped_release release;
        t = track_forward(self.model(), *start_pose, readings, tracking);
    }
    if (t.status != TrackStatus::Ok) {
        throw_invalid("q[" + std::to_string(t.failed_row) + "]",
                      t.message.substr(t.message.find(": ") + 2) + " (row " + std::to_string(t.failed_row) + ")");
    }
    std::vector<ForwardSolution> rows(t.poses.size());
    std::vector<const ForwardSolution*> pointers(t.poses.size());
    py::array_t<double> step(static_cast<py::ssize_t>(t.poses.size()));
    for (std::size_t k = 0; k < t.poses.size(); ++k) {
        const TrackedPose& p = t.poses[k];
        if (tracking.forward.working_mode && !(p.working_mode == *tracking.forward.working_mode)) {
            throw_invalid("q[" + std::to_string(k) + "]", "the tracked pose leaves the working mode " +
                                                              tracking.forward.working_mode->str() + " for " +
                                                              p.working_mode.str() + " (row " + std::to_string(k) + ")");
        }
        const std::optional<ForwardSolution> s =
            forward_solution(self.model(), readings[k], p.pose, p.working_mode, tracking.forward.index);
        if (!s) throw Error(Error::Kind::Internal, "q[" + std::to_string(k) + "]", "the tracked pose is unreachable");
        rows[k] = *s;
        rows[k].pose = p.pose;  // phi continuous along the rows
        pointers[k] = &rows[k];
        step.mutable_data()[k] = p.step;
    }
    py::dict d = solution_dict(pointers);
    d["step"] = step;
    return d;
}

}  // namespace

void bind_forward(py::module_& m, py::class_<PyMechanism>& mechanism) {
    m.def("forward_kinematics", &forward_one, py::arg("mode"), py::arg("q_deg"), py::arg("geometry") = py::none(),
          py::kw_only(), py::arg("working_mode") = py::none(),
          R"doc(Every pose that gives one reading of the actuated joints (docs/forward-kinematics.md).

mode: the actuating mode, 1-8 (Table 1).
q_deg: q1, q2, q3 in degrees, as the trajectory CSV's q columns: alpha_i for a leg
    driving its first joint, delta_i (relative drive) or theta_i (parallelogram drive)
    for one driving its second; any multiple of 360 may be added.
geometry: None (the paper's mechanism), a geometry file path or a dict in its form.
working_mode: keep only the solutions in this working mode, e.g. "+++" (None: all).

Returns a dict of arrays of length k, the number of solutions (at most six, in
increasing phi): x, y, phi_deg, working_mode (str), inv_kappa and psi_deg in that
working mode, parallel_singularity (|det A| / prod |A_i|, 0 at a forward singularity);
and near_singularity (bool) for the reading. No solution is no error: k = 0.
Raises ValueError naming a bad value (mode 9, a NaN in q_deg, ...).)doc");

    mechanism.def("forward_kinematics", &forward_many, py::arg("modes"), py::arg("q"), py::kw_only(),
                  py::arg("working_mode") = py::none(), py::arg("threads") = 0,
                  R"doc(The forward kinematics of many readings, vectorised (docs/forward-kinematics.md).

modes: actuating modes 1-8, shape (N,); q: the readings in degrees, shape (N, 3).
working_mode: keep only the solutions in this working mode, e.g. "+++" (None: all).
threads: 0 uses two threads from 5000 readings on; n > 0 uses up to n.

Returns a dict of flat arrays, one entry per solution, readings in order and each
reading's solutions in increasing phi: row (int64, the 0-based index of the reading in
modes and q), x, y, phi_deg, working_mode (str), inv_kappa, psi_deg,
parallel_singularity and near_singularity (the reading's flag); and offsets (N + 1,):
the solutions of reading k are offsets[k]:offsets[k + 1]. The `vam forward` program's
row is 1-based (the data row of its file): Python's is the array index.
Raises ValueError naming the bad value, e.g. "modes[4]" or "q[7, 2]".)doc");

    mechanism.def("track_forward", &track, py::arg("modes"), py::arg("q"), py::arg("start"), py::kw_only(),
                  py::arg("working_mode") = py::none(),
                  R"doc(One continuous pose per reading, from a known start (docs/forward-kinematics.md, "Tracking").

modes (N,), q (N, 3) in degrees: as forward_kinematics. start: the pose
(x, y, phi_deg) of the first reading, one of its solutions (within 1e-6 rho). Each
reading's pose is its solution nearest the previous pose; the assembly mode is kept
through changes of the actuating mode (switches).

Returns a dict of arrays of length N: x, y, phi_deg (continuous), working_mode,
inv_kappa, psi_deg, parallel_singularity and step (the path-metric distance from the
previous pose). Raises ValueError naming the reading that cannot be reached
continuously, "q[k]: ambiguous: ..." or "q[k]: no nearby solution: ..." (k 0-based),
and "start: ..." for a start that does not give the first reading.)doc");
}

}  // namespace vam::python
