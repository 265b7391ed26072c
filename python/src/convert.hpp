#pragma once
// Conversions between Python values and the library's inputs, shared by every part of
// the module. Errors are vam::Error(InvalidInput) naming the Python argument, so the
// module's translator turns them into ValueError with the CLI's wording.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/collision/scene.hpp"

namespace vam::python {

namespace py = pybind11;

/// Text of a file named by a str or os.PathLike, read as the CLI reads it. A missing or
/// unreadable file is invalid input here (docs/conventions.md section 9), not an I/O failure.
/// Returns the path as given in `path_out` (it names the file in messages); `what`
/// names the argument when the path itself is wrong.
std::string read_input_file(const py::handle& path, const std::string& what, std::string& path_out);

/// True for str and os.PathLike values.
bool is_path(const py::handle& value);

/// JSON text of a dict (nested lists, numbers, strings; numpy arrays and scalars too,
/// through their tolist()). `what` names the argument in messages.
std::string json_text(const py::handle& value, const std::string& what);

/// A Python value as JSON, for the request layer's option values: None, bools, ints,
/// floats (infinities and NaN kept, for the layer to name), str and os.PathLike (as
/// text), dicts with str keys, and sequences (lists, tuples, numpy arrays and scalars).
/// Anything else is invalid input naming `what`.
nlohmann::json json_value(const py::handle& value, const std::string& what);

/// The validated model: the paper's mechanism for None, else a geometry file path or a
/// dict in that file's form (docs/conventions.md section 1).
Mechanism mechanism_from(const py::handle& geometry);

/// The index options and thresholds of the keyword arguments, validated; messages name
/// the arguments ("index", "length", "min_inv_kappa", "max_psi").
IndexOptions index_options_from(const std::string& index, double length);
/// The thresholds also warn (vam.OptionWarning) when they validate but make little
/// sense, as the vam program does (vam::io::unusual_thresholds), unless `warn` is false.
Thresholds thresholds_from(double min_inv_kappa, double max_psi, bool warn = true);

/// The module's warning categories: vam.OptionWarning (a UserWarning: an option that
/// makes little sense) and its subclass vam.IneffectiveOptionWarning (an option that
/// has no effect in the call). Called once, when the module is made.
void register_warnings(py::module_& m);

enum class WarningKind { Option, IneffectiveOption };

/// warnings.warn(line, category) for each line, pointing at the caller; a warnings
/// filter that turns it into an error raises it (py::error_already_set).
void warn(const std::vector<std::string>& lines, WarningKind kind);

/// The obstacle scene (docs/conventions.md section 7): null for None, else a scene file path or a dict
/// in that file's form, validated.
std::shared_ptr<const Scene> scene_from(const py::handle& scene);

/// A JSON document as Python objects (dict, list, float, int, str, None).
py::object to_python(const nlohmann::json& document);

/// The shortest text that reads back to the same double (io::format_double).
std::string number_text(double value);

}  // namespace vam::python
