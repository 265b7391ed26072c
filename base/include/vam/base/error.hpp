#pragma once
// The one exception type of the library: every public entry point that rejects
// its input throws vam::Error naming the offending field and the reason.

#include <stdexcept>
#include <string>

namespace vam {

class Error : public std::runtime_error {
public:
    enum class Kind {
        InvalidInput,  ///< a value, a file's content or a row is wrong (CLI exit 3)
        Io,            ///< a file cannot be read or written (CLI exit 1)
        Internal,      ///< a check of the library's own result failed (CLI exit 1)
    };

    Error(Kind kind, std::string field, std::string reason);

    Kind kind() const noexcept { return kind_; }
    /// The name of the wrong value (e.g. "geometry.distal_lengths[1]", "line 4").
    const std::string& field() const noexcept { return field_; }
    const std::string& reason() const noexcept { return reason_; }

private:
    Kind kind_;
    std::string field_;
    std::string reason_;
};

/// Shorthand for Error(Kind::InvalidInput, field, reason).
[[noreturn]] void throw_invalid(const std::string& field, const std::string& reason);

/// Throws InvalidInput unless value is finite.
void require_finite(const std::string& field, double value);

}  // namespace vam
