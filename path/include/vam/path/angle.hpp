#pragma once
// The orientation angle phi of a pose wrapped into one turn.

namespace vam {

/// phi wrapped into [-pi, pi); values already in [-pi, pi] are returned unchanged (bit
/// for bit), so a wrapped pose and its source compare equal when no wrap was needed.
double wrap_angle(double phi);

}  // namespace vam
