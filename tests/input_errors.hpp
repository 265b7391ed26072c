#pragma once
// What an invalid input file raises: the loaders must throw vam::Error of kind
// InvalidInput, naming the bad field.

#include <string>

#include <catch2/catch.hpp>

#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"

namespace vam::test {

/// Runs load(); the invalid-input vam::Error it throws (its kind is checked), as its
/// field (`field` true) or its message, or "(accepted)" when it throws nothing.
template <class Load>
std::string invalid_input(Load&& load, bool field) {
    try {
        load();
    } catch (const Error& e) {
        CHECK(e.kind() == Error::Kind::InvalidInput);
        return field ? e.field() : std::string(e.what());
    }
    return "(accepted)";
}

/// The field a geometry file's error names.
inline std::string geometry_error_field(const std::string& json) {
    return invalid_input([&] { Geometry::from_json(json, "g"); }, true);
}

/// The message of a geometry file's error.
inline std::string geometry_error(const std::string& json) {
    return invalid_input([&] { Geometry::from_json(json, "g"); }, false);
}


inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace vam::test
