#pragma once
// Reading a whole input file for the JSON loaders (geometry, scene).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vam/kinematics/error.hpp"

namespace vam::detail {

/// The file's bytes; Error::Kind::Io naming the path when it is a directory or cannot be read.
inline std::string read_text_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(Error::Kind::Io, path, "is a directory, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(Error::Kind::Io, path, "cannot be read");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(Error::Kind::Io, path, "read failed");
    return ss.str();
}

}  // namespace vam::detail
