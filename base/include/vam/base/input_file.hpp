#pragma once
// The one reader of input files (geometry, scene, design, CSV and pose files): bounded,
// so /dev/zero or a runaway pipe is an error rather than an out-of-memory kill.

#include <cstddef>
#include <string>

namespace vam {

/// Inputs larger than this are refused (InvalidInput): about 100 million CSV rows.
constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

/// Reads a whole file (or stdin for "-"); throws vam::Error(Io) when it cannot be read
/// (a directory included), InvalidInput when it exceeds `max_bytes`, naming the file.
std::string read_input_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

}  // namespace vam
