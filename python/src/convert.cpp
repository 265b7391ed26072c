#include "convert.hpp"

#include <cstdio>

#include "vam/base/error.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/option_notes.hpp"
#include "vam/base/input_file.hpp"

namespace vam::python {

bool is_path(const py::handle& value) {
    // Looked up per call: a static py::object would outlive the interpreter.
    return py::isinstance<py::str>(value) || py::isinstance(value, py::module_::import("os").attr("PathLike"));
}

std::string read_input_file(const py::handle& path, const std::string& what, std::string& path_out) {
    path_out = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
    if (path_out.empty()) throw_invalid(what, "is an empty path");
    try {
        return ::vam::read_input_file(path_out);
    } catch (const Error& e) {
        if (e.kind() == Error::Kind::Io) throw Error(Error::Kind::InvalidInput, e.field(), e.reason());
        throw;
    }
}

std::string json_text(const py::handle& value, const std::string& what) {
    // numpy arrays and scalars become lists and numbers; anything else JSON cannot say
    // is named in the error.
    const py::cpp_function to_plain([](py::handle item) -> py::object {
        if (py::hasattr(item, "tolist")) return item.attr("tolist")();
        throw py::type_error("holds " + py::repr(item).cast<std::string>() + ", which JSON cannot represent");
    });
    try {
        return py::module_::import("json").attr("dumps")(value, py::arg("default") = to_plain,
                                                         py::arg("allow_nan") = false)
            .cast<std::string>();
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
        // allow_nan=False: NaN and infinities are not JSON (the file format has none either).
        throw Error(Error::Kind::InvalidInput, what,
                    "cannot be written as JSON: " + py::str(e.value()).cast<std::string>());
    }
}

nlohmann::json json_value(const py::handle& value, const std::string& what) {
    if (value.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::int_>(value)) {
        try {
            return value.cast<long long>();
        } catch (const py::cast_error&) {
            return value.cast<double>();  // beyond 64 bits: the bounds name it
        }
    }
    if (py::isinstance<py::float_>(value)) return value.cast<double>();
    if (is_path(value)) return py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
    if (py::isinstance<py::dict>(value)) {
        nlohmann::json object = nlohmann::json::object();
        for (const auto item : py::reinterpret_borrow<py::dict>(value)) {
            if (!py::isinstance<py::str>(item.first))
                throw_invalid(what, "has the key " + py::repr(item.first).cast<std::string>() + ", not a str");
            const std::string key = item.first.cast<std::string>();
            object[key] = json_value(item.second, what + "." + key);
        }
        return object;
    }
    if (py::hasattr(value, "tolist")) {  // numpy arrays and scalars
        const py::object plain = value.attr("tolist")();
        if (!py::hasattr(plain, "tolist")) return json_value(plain, what);
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        nlohmann::json array = nlohmann::json::array();
        std::size_t i = 0;
        for (const py::handle item : value) array.push_back(json_value(item, what + "[" + std::to_string(i++) + "]"));
        return array;
    }
    throw_invalid(what, "must be a number, a string, a sequence or a dict, got " + py::repr(value).cast<std::string>());
}

Mechanism mechanism_from(const py::handle& geometry) {
    if (geometry.is_none()) return Mechanism{};
    if (is_path(geometry)) {
        std::string path;
        const std::string text = read_input_file(geometry, "geometry", path);
        return Mechanism{Geometry::from_json(text, path)};
    }
    if (py::isinstance<py::dict>(geometry)) return Mechanism{Geometry::from_json(json_text(geometry, "geometry"), "geometry")};
    throw_invalid("geometry", "must be None, a geometry file path or a dict in that file's form, got " +
                                  py::str(py::type::handle_of(geometry).attr("__name__")).cast<std::string>());
}

IndexOptions index_options_from(const std::string& index, double length) {
    IndexOptions o;
    o.index = parse_condition_index(index);  // its field is already "index"
    o.normalizing_length = length;
    try {
        o.validate();
    } catch (const Error& e) {
        throw Error(e.kind(), "length", e.reason() + ", got " + number_text(length));
    }
    return o;
}

Thresholds thresholds_from(double min_inv_kappa, double max_psi, bool warn_unusual) {
    Thresholds t;
    t.min_inv_kappa = min_inv_kappa;
    t.max_psi_deg = max_psi;
    try {
        t.validate();
    } catch (const Error& e) {
        const bool kappa = e.field() == "min_inv_kappa";
        throw Error(e.kind(), kappa ? "min_inv_kappa" : "max_psi",
                    e.reason() + ", got " + number_text(kappa ? min_inv_kappa : max_psi));
    }
    if (warn_unusual) warn(io::unusual_thresholds(t, io::Spelling::Python), WarningKind::Option);
    return t;
}

namespace {
PyObject* option_warning = nullptr;
PyObject* ineffective_option_warning = nullptr;
}  // namespace

void register_warnings(py::module_& m) {
    option_warning = PyErr_NewExceptionWithDoc(
        "vam.OptionWarning",
        "An option that validates but makes little sense, such as max_psi=1.3 (degrees, not radians).",
        PyExc_UserWarning, nullptr);
    if (option_warning == nullptr) throw py::error_already_set();
    ineffective_option_warning = PyErr_NewExceptionWithDoc(
        "vam.IneffectiveOptionWarning",
        "An option that has no effect in the call, such as planner= with along= (docs/conventions.md section 6).",
        option_warning, nullptr);
    if (ineffective_option_warning == nullptr) throw py::error_already_set();
    // The module keeps them (and so do these pointers, for the life of the process).
    m.attr("OptionWarning") = py::reinterpret_borrow<py::object>(option_warning);
    m.attr("IneffectiveOptionWarning") = py::reinterpret_borrow<py::object>(ineffective_option_warning);
}

void warn(const std::vector<std::string>& lines, WarningKind kind) {
    PyObject* category = kind == WarningKind::Option ? option_warning : ineffective_option_warning;
    for (const std::string& line : lines) {
        // stacklevel 1 from C++: the warning points at the Python line that called.
        if (PyErr_WarnEx(category, line.c_str(), 1) != 0) throw py::error_already_set();
    }
}

std::shared_ptr<const Scene> scene_from(const py::handle& scene) {
    if (scene.is_none()) return nullptr;
    if (is_path(scene)) {
        std::string path;
        const std::string text = read_input_file(scene, "scene", path);
        return std::make_shared<const Scene>(Scene::from_json(text, path));
    }
    if (py::isinstance<py::dict>(scene)) {
        return std::make_shared<const Scene>(Scene::from_json(json_text(scene, "scene"), "scene"));
    }
    throw_invalid("scene", "must be None, a scene file path or a dict in that file's form, got " +
                               py::str(py::type::handle_of(scene).attr("__name__")).cast<std::string>());
}

py::object to_python(const nlohmann::json& document) {
    // nlohmann writes the shortest text that reads back to the same double, and
    // Python's float() reads it back exactly: the values are the CLI's, bit for bit.
    return py::module_::import("json").attr("loads")(document.dump());
}

std::string number_text(double value) { return io::format_double(value); }

}  // namespace vam::python
