#include "vam/base/error.hpp"

#include <cmath>

namespace vam {

Error::Error(Kind kind, std::string field, std::string reason)
    : std::runtime_error(field + ": " + reason), kind_(kind), field_(std::move(field)), reason_(std::move(reason)) {}

void throw_invalid(const std::string& field, const std::string& reason) {
    throw Error(Error::Kind::InvalidInput, field, reason);
}

void require_finite(const std::string& field, double value) {
    if (!std::isfinite(value)) throw_invalid(field, "must be a finite number");
}

}  // namespace vam
