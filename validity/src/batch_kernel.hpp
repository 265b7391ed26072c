#pragma once
// What the SIMD kernel of BatchEvaluator reads (batch_kernel.cpp): the mechanism's
// constants, flattened, and one span of poses with its outputs.

#include <array>
#include <cstddef>
#include <cstdint>

#include "vam/kinematics/actuating_mode.hpp"

namespace vam::detail {

// A joint angle is inside [lo, hi] (docs/conventions.md section 7, width <= 360 deg) when its angular
// distance from the middle of the interval is at most half its width: with v the
// direction whose angle it is, v . (cos mid, sin mid) >= cos(half) |v|.
struct AngleInterval2 {
    double cos_mid = 1.0, sin_mid = 0.0, cos_half = -1.0;
};

// Which angle a limit bounds; the direction v of each (u = B - A, w = C - B, q = P - C):
// alpha: u; elbow: (u . w, u x w); absolute distal: w; platform: (w . q, w x q).
enum class LimitedAngle : int { Alpha = 0, Elbow = 1, AbsoluteDistal = 2, Platform = 3 };

struct AngleLimit {
    LimitedAngle angle = LimitedAngle::Alpha;
    int leg = 0;
    AngleInterval2 interval;
};

struct BatchConstants {
    std::array<double, 3> ax{}, ay{};     // A_i
    std::array<double, 3> cix{}, ciy{};   // c_i in the platform frame
    std::array<double, 3> l1_sq{}, l1_sq_minus_l2_sq{};
    std::array<double, 3> sign{};         // working mode: +1 or -1
    std::array<double, 3> min_reach{}, max_reach{};
    bool relative = true;  // drive model of the delta force line
    bool use_b = true;     // J index (divides by B) or A index
    double length_sq = 1.0;
    double kappa_factor = 9.0;  // 9 L^2
    // An optional second condition index, evaluated with the first for its kappa
    // criterion only (Tables 2-3 want J and A at every pose).
    bool second = false, second_use_b = false;
    double second_length_sq = 1.0, second_kappa_factor = 9.0;
    double min_inv_kappa = 0.15, min_cos_psi = 0.0;          // the criteria, as CriteriaEvaluator
    double min_inv_kappa_sq = 0.0225, min_cos_psi_sq = 0.0;  // validity, as ModeEvaluator
    std::array<double, 8> mode_bit{};  // by mask: 2^(number - 1), as a double the kernel adds up
    int limit_count = 0;
    std::array<AngleLimit, 12> limits{};
};

struct BatchSpan {
    const double *x = nullptr, *y = nullptr, *cos_phi = nullptr, *sin_phi = nullptr;
    std::size_t count = 0;
    unsigned wanted = 0;  // BatchOutput flags
    std::uint8_t* feasible = nullptr;
    ModeSet *valid = nullptr, *psi_holds = nullptr, *kappa_holds = nullptr, *second_kappa_holds = nullptr;
    double *inv_kappa = nullptr, *cos_psi = nullptr;  // mode-major, rows `stride` apart
    std::size_t stride = 0;
};

void evaluate_batch_kernel(const BatchConstants& constants, const BatchSpan& span);
const char* batch_kernel_target();

}  // namespace vam::detail
