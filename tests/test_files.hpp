#pragma once
// Files for the tests: fresh scratch folders under the build tree, reading and writing
// whole files.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vam::test {

namespace fs = std::filesystem;

/// A fresh, empty folder <build tree>/<suite>/<name>. CTest runs test cases as parallel
/// processes: a name used by more than one case must make itself unique (e.g. with the
/// process id).
inline fs::path scratch_dir(const std::string& suite, const std::string& name) {
    const fs::path dir = fs::path(VAM_BINARY_DIR) / suite / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// The whole file, bytes as they are; empty when it cannot be read.
inline std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Writes `text` to `path`, replacing what was there.
inline void spit(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// The number of entries in a folder.
inline int entries(const fs::path& dir) {
    int n = 0;
    for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++n;
    return n;
}

}  // namespace vam::test
