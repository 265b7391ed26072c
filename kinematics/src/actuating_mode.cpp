#include "vam/kinematics/actuating_mode.hpp"

#include "vam/base/error.hpp"

namespace vam {
namespace {

// Table 1, row n (1-based) -> which legs drive delta (bit i = leg i+1).
constexpr std::array<unsigned, 8> kMaskOfNumber{{0b000, 0b100, 0b010, 0b001, 0b110, 0b011, 0b101, 0b111}};

}  // namespace

const char* to_string(Actuation actuation) noexcept { return actuation == Actuation::Delta ? "delta" : "alpha"; }

unsigned ActuatingMode::number_to_mask(int number) noexcept { return kMaskOfNumber[number - 1]; }

int ActuatingMode::mask_to_number(unsigned mask) noexcept {
    for (int n = 1; n <= 8; ++n) {
        if (kMaskOfNumber[n - 1] == mask) return n;
    }
    return 0;  // unreachable for a 3-bit mask
}

ActuatingMode ActuatingMode::from_number(int number) {
    if (number < 1 || number > 8) {
        throw_invalid("actuating mode", "must be 1 to 8 (Table 1), got " + std::to_string(number));
    }
    return ActuatingMode(number_to_mask(number));
}

ActuatingMode ActuatingMode::from_mask(unsigned mask) {
    if (mask > 7u) throw_invalid("actuating mode mask", "must be 0 to 7");
    return ActuatingMode(mask);
}

int ActuatingMode::clutch_changes_to(ActuatingMode other) const noexcept {
    return __builtin_popcount(mask_ ^ other.mask_);
}

std::string ActuatingMode::active_joints() const {
    std::string s = "(";
    for (int leg = 0; leg < 3; ++leg) {
        if (leg) s += ", ";
        s += to_string(actuation(leg)) + std::to_string(leg + 1);
    }
    return s + ")";
}

const std::array<ActuatingMode, 8>& all_actuating_modes() {
    static const std::array<ActuatingMode, 8> modes = [] {
        std::array<ActuatingMode, 8> m{};
        for (int n = 1; n <= 8; ++n) m[n - 1] = ActuatingMode::from_number(n);
        return m;
    }();
    return modes;
}

ModeSet ModeSet::of(const std::vector<int>& numbers, const std::string& field) {
    if (numbers.empty()) throw_invalid(field, "names no actuating mode");
    ModeSet set;
    for (const int n : numbers) {
        if (n < 1 || n > 8) throw_invalid(field, "actuating modes are 1 to 8, got " + std::to_string(n));
        set.insert(ActuatingMode::from_number(n));
    }
    return set;
}

std::vector<int> ModeSet::numbers() const {
    std::vector<int> out;
    for (int n = 1; n <= 8; ++n) {
        if ((bits_ >> (n - 1)) & 1u) out.push_back(n);
    }
    return out;
}

std::string ModeSet::str() const {
    std::string s = "{";
    bool first = true;
    for (int n = 1; n <= 8; ++n) {
        if ((bits_ >> (n - 1)) & 1u) {
            if (!first) s += ", ";
            s += std::to_string(n);
            first = false;
        }
    }
    return s + "}";
}

WorkingMode WorkingMode::parse(const std::string& text) {
    if (text.size() != 3) throw_invalid("working_mode", "must be three signs such as \"+++\", got \"" + text + "\"");
    WorkingMode w;
    for (int i = 0; i < 3; ++i) {
        if (text[i] == '+') w.sign[i] = +1;
        else if (text[i] == '-') w.sign[i] = -1;
        else throw_invalid("working_mode", "must be three signs such as \"+-+\", got \"" + text + "\"");
    }
    return w;
}

std::string WorkingMode::str() const {
    std::string s;
    for (int v : sign) s += v > 0 ? '+' : '-';
    return s;
}

}  // namespace vam
