#pragma once
// The straightforward implementation the benchmarks compare against: the same maths as
// the library (docs/conventions.md sections 1-3) written the textbook way with dynamic-size Eigen
// matrices. Angles by atan2 / acos, K = B^-1 A by an LU solve, kappa_F from the
// Frobenius norms of K and K^-1, psi from the explicit intersection of two force lines.
// It allocates on every call, as such code does; it is a yardstick, not a library.

#include <Eigen/Dense>

#include "vam/kinematics/indices.hpp"

namespace vam::bench::reference {

/// Joint positions as 2 x 3 matrices, column i for leg i.
struct Posture {
    Eigen::MatrixXd a, b, c;
    Eigen::VectorXd p;
};

/// Elbow angle by the law of cosines, B_i = A_i + l1 (cos, sin)(theta_i +- g_i).
bool inverse_kinematics(const Geometry& geometry, const Pose& pose, Posture& out);

/// kappa_F^-1 and psi of one mode, and validity under `thresholds`.
struct Indices {
    double inv_kappa = 0.0;
    double psi_deg = 90.0;
    bool valid = false;
};
Indices evaluate(const Geometry& geometry, const Posture& q, ActuatingMode mode, const IndexOptions& index,
                 double length, const Thresholds& thresholds);

/// The eight modes, bit (number - 1) set when valid; 0 when unreachable.
unsigned valid_modes(const Geometry& geometry, const Pose& pose, const IndexOptions& index, double length,
                     const Thresholds& thresholds);

}  // namespace vam::bench::reference
