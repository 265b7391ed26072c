#pragma once
// The one reader of the project's JSON documents (geometry, scene and design files):
// bounded in size and depth, strict about duplicate keys, so no document can exhaust
// memory or the stack (docs/conventions.md section 6).

#include <cstddef>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace vam {

/// Documents larger than this are refused: far above any real geometry or scene.
constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;
/// Nesting deeper than this is refused: the deepest real document nests 5 levels.
constexpr int kMaxJsonDepth = 64;

/// Parses `text` as one JSON document; throws vam::Error(InvalidInput) naming `source`
/// when it is malformed, larger than kMaxJsonBytes, nested deeper than kMaxJsonDepth, or
/// repeats a key within one object.
nlohmann::json parse_json_document(const std::string& text, const std::string& source);

/// parse_json_document(), and the document must be an object.
nlohmann::json parse_json_object(const std::string& text, const std::string& source);

}  // namespace vam
