#pragma once
// Messages name the flag the user typed, not the library's field (docs/conventions.md
// section 6): a library check wrapped here has its vam::Error's field replaced.

#include <initializer_list>
#include <string>
#include <utility>

#include "vam/base/error.hpp"

namespace vam::cli {

/// Runs `check` (a validate() or parse call) and returns its result; a vam::Error naming
/// one of the fields in `flags` ({field, flag} pairs) is rethrown naming the flag, with
/// the same kind and reason.
template <class F>
decltype(auto) naming_flags(std::initializer_list<std::pair<const char*, const char*>> flags, F&& check) {
    try {
        return check();
    } catch (const Error& e) {
        for (const auto& [field, flag] : flags) {
            if (e.field() == field) throw Error(e.kind(), flag, e.reason());
        }
        throw;
    }
}

}  // namespace vam::cli
