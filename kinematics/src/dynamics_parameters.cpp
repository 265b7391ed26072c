#include "vam/kinematics/dynamics_parameters.hpp"

#include <cmath>

#include "dynamics_checks.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/base/number_text.hpp"

namespace vam {
namespace detail {

constexpr double kMaxDynamicsValue = 1e9;
constexpr double kMinPositiveDynamicsValue = 1e-9;

void check_value(const std::string& field, double value, Bound bound) {
    require_finite(field, value);
    if (bound == Bound::NonNegative && !(value >= 0.0)) throw_invalid(field, "must be >= 0");
    if (bound == Bound::Positive && !(value > 0.0)) throw_invalid(field, "must be > 0");
    // Masses, inertias, lengths, gravity and torques enter products of up to four
    // factors with the rates: beyond these bounds the torques overflow or lose their digits.
    if (std::fabs(value) > kMaxDynamicsValue) {
        throw_invalid(field, "magnitude above the bound 1e+09 (the torques would overflow), got " + number_text(value));
    }
    if (bound == Bound::Positive && value < kMinPositiveDynamicsValue) {
        throw_invalid(field, "below the bound 1e-09 (the model's sums would lose their digits), got " + number_text(value));
    }
}

void check_legs(const std::string& field, const LegValues& values, Bound bound) {
    for (int i = 0; i < 3; ++i) check_value(field + "[" + std::to_string(i) + "]", values[i], bound);
}

}  // namespace detail

void DynamicsParameters::validate(DriveModel drive) const {
    using detail::Bound;
    using detail::check_legs;
    using detail::check_value;
    const std::string d = "dynamics.";
    check_value(d + "length_unit_m", length_unit_m, Bound::Positive);
    for (const auto& [name, link] : {std::pair<const char*, const LinkInertia*>{"proximal", &proximal},
                                     {"distal", &distal}}) {
        check_legs(d + name + ".mass", link->mass, Bound::NonNegative);
        check_legs(d + name + ".com", link->com, Bound::Finite);
        if (link->inertia) check_legs(d + name + ".inertia", *link->inertia, Bound::NonNegative);
    }
    check_value(d + "platform.mass", platform.mass, Bound::NonNegative);
    if (platform.inertia) check_value(d + "platform.inertia", *platform.inertia, Bound::NonNegative);
    check_value(d + "payload.mass", payload.mass, Bound::NonNegative);
    check_value(d + "payload.inertia", payload.inertia, Bound::NonNegative);
    check_value(d + "payload.offset[0]", payload.offset.x(), Bound::Finite);
    check_value(d + "payload.offset[1]", payload.offset.y(), Bound::Finite);
    check_legs(d + "rotor_inertia", rotor_inertia, Bound::NonNegative);
    if (parallelogram) {
        if (drive != DriveModel::Parallelogram)
            throw_invalid(d + "parallelogram", "only applies with \"drive\": \"parallelogram\"");
        if (parallelogram->crank_length)
            check_legs(d + "parallelogram.crank_length", *parallelogram->crank_length, Bound::Positive);
        check_legs(d + "parallelogram.crank_mass", parallelogram->crank_mass, Bound::NonNegative);
        check_legs(d + "parallelogram.coupler_mass", parallelogram->coupler_mass, Bound::NonNegative);
    }
    check_value(d + "gravity[0]", gravity.x(), Bound::Finite);
    check_value(d + "gravity[1]", gravity.y(), Bound::Finite);
    if (max_torque) check_legs(d + "max_torque", *max_torque, Bound::Positive);
}

}  // namespace vam
