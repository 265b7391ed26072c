#pragma once
// Option values from any key -> value source, read against the option table
// (options.hpp). The vam program gives each typed flag's text, the Python module its
// keyword arguments and the server its JSON body, all as JSON values keyed by the
// option's key; the readers below check each against its entry (type, finiteness,
// bounds) and name the option as the caller spelled it ("--switch-cost" / "switch_cost").
// Every front end reads numbers by the same rules: decimal only ("0x10" and "1e" are not
// numbers, "010" is ten), finite, within the bounds.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vam/kinematics/actuating_mode.hpp"
#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/kinematics/pose.hpp"
#include "vam/collision/scene.hpp"
#include "vam/requests/options.hpp"

namespace vam::requests {

class OptionValues {
public:
    /// Values of `command`'s options as `spelling` names them. `text` is true for the
    /// command line, whose values are all text (read by each option's type); otherwise
    /// a value must have the type its option takes (a number is a JSON number).
    /// `read_files`: a text value of a file option (a geometry, a scene, a pose path)
    /// names a file to read; a server, whose callers are remote, passes false and takes
    /// only their objects.
    OptionValues(std::string command, Spelling spelling, bool text, bool read_files);

    /// Sets the value of the option `key` (throws std::logic_error for a key the table
    /// does not have for the command: a front end's mistake, not the user's).
    void set(const std::string& key, nlohmann::json value);
    /// Throws vam::Error(InvalidInput) naming `name` (as the caller spelled it) when
    /// the command or `front_end` has no such option: "unknown key" / "unknown option".
    void set_by_name(const std::string& name, nlohmann::json value, FrontEnd front_end);

    bool has(const std::string& key) const { return values_.count(key) > 0; }
    const std::string& command() const { return command_; }
    Spelling spelling() const { return spelling_; }
    /// The option's name as the caller spells it.
    std::string name(const std::string& key) const;
    /// The keys given, in table order.
    std::vector<std::string> given() const;

    // Typed reads: the value given, else the table's default (an option with no default
    // and no value is std::nullopt / empty). Each throws vam::Error(InvalidInput) naming
    // the option when the value is not of its type or outside its bounds.
    double real(const std::string& key) const;
    std::optional<double> real_if_given(const std::string& key) const;
    long long integer(const std::string& key) const;
    std::string text(const std::string& key) const;    ///< Text and Choice (a choice is checked)
    std::optional<Pose> pose(const std::string& key) const;           ///< phi in radians
    std::optional<Eigen::Vector3d> triple(const std::string& key) const;
    /// A Joints option: one number (all three joints) or three, each checked against the
    /// option's bounds; empty when not given (the caller takes its default). A joint is
    /// named "--max-joint-velocity Q2" on the command line, "max_joint_velocity[1]" elsewhere.
    std::optional<std::array<double, 3>> joints(const std::string& key) const;
    /// The name of joint `index` (0-2) of the option `key`, as joints() names it.
    std::string joint_name(const std::string& key, int index) const;
    std::optional<ModeSet> modes(const std::string& key) const;
    std::map<std::string, std::string> params(const std::string& key) const;
    /// A pose path: a CSV file (x,y,phi_deg) named by text, or a sequence of poses;
    /// `lines` gets each pose's line in the file (empty for a sequence). At most
    /// kMaxPathPoses poses.
    std::vector<Pose> poses(const std::string& key, std::vector<int>* lines = nullptr) const;
    /// A geometry (a file name, or its object) as a validated mechanism; the paper's
    /// when not given.
    Mechanism mechanism(const std::string& key) const;
    /// A scene (a file name, or its object); null when not given.
    std::shared_ptr<const Scene> scene(const std::string& key) const;
    bool flag(const std::string& key) const;

    /// Throws vam::Error(InvalidInput) naming the option `key`, with `reason`.
    [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

private:
    const OptionSpec& spec(const std::string& key) const;
    const nlohmann::json* value(const std::string& key) const;
    double number_of(const OptionSpec& spec, const nlohmann::json& v, const std::string& name) const;

    std::string command_;
    Spelling spelling_;
    bool text_;
    bool read_files_;
    std::map<std::string, nlohmann::json> values_;
};

/// The validity thresholds min_inv_kappa and max_psi, validated; a bad one is named as
/// the caller spells it, with its value. The warnings about values that validate but
/// make little sense (a max_psi that looks like radians, ...) are added to `unusual`.
Thresholds read_thresholds(const OptionValues& values, std::vector<std::string>& unusual);
/// The condition index and its normalising length (index, length), validated.
IndexOptions read_index_options(const OptionValues& values);

/// A given pose path holds at most this many poses (the schedule's memory grows with them).
constexpr std::size_t kMaxPathPoses = 20000;

/// Checks `value` against the bounds of `spec` (a number, or one component of a
/// triple); `shown` is the value as the caller wrote it. Throws vam::Error(InvalidInput)
/// naming `name`.
void check_bounds(const OptionSpec& spec, double value, const std::string& shown, const std::string& name);

/// A bound as messages show it: "%.10g" (bounds are round numbers: "1000000", "0.0001").
std::string bound_text(double value);

/// A finite decimal number from text: digits, sign, point and exponent only (no
/// hexadecimal, no "inf"); throws vam::Error(InvalidInput) naming `name`.
double decimal_number(const std::string& text, const std::string& name);

}  // namespace vam::requests
