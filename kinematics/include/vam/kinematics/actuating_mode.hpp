#pragma once
// Actuating modes (paper Table 1) and working modes (elbow branches).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vam {

/// Which joint of a leg is driven: the first revolute joint (alpha_i, link A_iB_i)
/// or, through the parallelogram, the second one (delta_i, link B_iC_i).
enum class Actuation : std::uint8_t { Alpha = 0, Delta = 1 };

/// "alpha" or "delta".
const char* to_string(Actuation actuation) noexcept;

/// One of the eight actuating modes, numbered 1-8 exactly as in the paper's Table 1:
/// 1=(a1,a2,a3) 2=(a1,a2,d3) 3=(a1,d2,a3) 4=(d1,a2,a3) 5=(a1,d2,d3) 6=(d1,d2,a3)
/// 7=(d1,a2,d3) 8=(d1,d2,d3). Users only ever see the number.
class ActuatingMode {
public:
    /// Throws vam::Error unless 1 <= number <= 8.
    static ActuatingMode from_number(int number);
    /// Internal 3-bit mask: bit i set means leg i (0-based) drives delta_i.
    static ActuatingMode from_mask(unsigned mask);

    constexpr ActuatingMode() = default;  // mode 1

    int number() const noexcept { return mask_to_number(mask_); }
    unsigned mask() const noexcept { return mask_; }
    Actuation actuation(int leg) const noexcept {
        return ((mask_ >> leg) & 1u) ? Actuation::Delta : Actuation::Alpha;
    }
    bool drives_delta(int leg) const noexcept { return ((mask_ >> leg) & 1u) != 0; }
    /// The driven joint of each leg: the mode's row of Table 1.
    std::array<Actuation, 3> driven_joints() const noexcept {
        return {{actuation(0), actuation(1), actuation(2)}};
    }
    /// Number of legs whose clutch differs between two modes.
    int clutch_changes_to(ActuatingMode other) const noexcept;
    /// E.g. "(alpha1, delta2, alpha3)".
    std::string active_joints() const;

    friend bool operator==(ActuatingMode a, ActuatingMode b) { return a.mask_ == b.mask_; }
    friend bool operator!=(ActuatingMode a, ActuatingMode b) { return a.mask_ != b.mask_; }

    /// The single place where Table 1's numbering meets the mask.
    static unsigned number_to_mask(int number) noexcept;  // number in 1..8
    static int mask_to_number(unsigned mask) noexcept;    // mask in 0..7

private:
    explicit constexpr ActuatingMode(unsigned mask) : mask_(mask) {}
    unsigned mask_ = 0;
};

/// All eight modes, in Table 1 order (1..8).
const std::array<ActuatingMode, 8>& all_actuating_modes();

/// A set of actuating modes; bit (number-1) set when the mode is a member.
class ModeSet {
public:
    constexpr ModeSet() = default;
    constexpr explicit ModeSet(std::uint8_t bits) : bits_(bits) {}
    static constexpr ModeSet all() { return ModeSet(0xFF); }
    /// The set of the modes numbered `numbers` (Table 1's 1..8), e.g. ModeSet::of({2, 3, 4}).
    /// Throws vam::Error(InvalidInput) naming `field` for a number outside 1..8 or an empty
    /// list; a mode named twice counts once.
    static ModeSet of(const std::vector<int>& numbers, const std::string& field = "modes");
    /// The set holding `mode` alone.
    static ModeSet of(ActuatingMode mode) noexcept { return ModeSet(static_cast<std::uint8_t>(1u << (mode.number() - 1))); }

    bool contains(ActuatingMode m) const noexcept { return (bits_ >> (m.number() - 1)) & 1u; }
    void insert(ActuatingMode m) noexcept { bits_ |= static_cast<std::uint8_t>(1u << (m.number() - 1)); }
    bool empty() const noexcept { return bits_ == 0; }
    int size() const noexcept { return __builtin_popcount(bits_); }
    std::uint8_t bits() const noexcept { return bits_; }
    /// E.g. "{1, 3, 4}".
    std::string str() const;
    /// The member modes' numbers, ascending.
    std::vector<int> numbers() const;

    friend ModeSet operator&(ModeSet a, ModeSet b) { return ModeSet(a.bits_ & b.bits_); }
    friend ModeSet operator|(ModeSet a, ModeSet b) { return ModeSet(a.bits_ | b.bits_); }
    friend bool operator==(ModeSet a, ModeSet b) { return a.bits_ == b.bits_; }

private:
    std::uint8_t bits_ = 0;
};

/// Elbow branch of each leg: +1 puts B_i at theta_i + g_i, i.e.
/// det[C_i - A_i, B_i - A_i] > 0; -1 the other branch. Default (+,+,+).
struct WorkingMode {
    std::array<int, 3> sign{{+1, +1, +1}};

    /// Parses "+++", "+-+", ...; throws vam::Error otherwise.
    static WorkingMode parse(const std::string& text);
    std::string str() const;
    friend bool operator==(const WorkingMode& a, const WorkingMode& b) { return a.sign == b.sign; }
};

}  // namespace vam
