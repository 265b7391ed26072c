#pragma once
// The Python-side Mechanism: the validated model, immutable once built.

#include "vam/kinematics/geometry.hpp"

namespace vam::python {

class PyMechanism {
public:
    explicit PyMechanism(Mechanism mechanism) : mechanism_(std::move(mechanism)) {}
    const Mechanism& model() const noexcept { return mechanism_; }

private:
    Mechanism mechanism_;
};

}  // namespace vam::python
