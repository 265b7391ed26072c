#pragma once
// Where the committed query set is found when no --queries / --optima is given, so that
// vam-bench works from any folder: $VAM_QUERIES_DIR, then the data folder of an installed
// copy (<prefix>/bin/vam-bench -> <prefix>/share/vam/queries), then the source tree the
// program was built from.


#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace vam::bench {

inline std::filesystem::path executable_dir() {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path{} : exe.parent_path();
}

/// The candidate folders in the order they are tried.
inline std::vector<std::filesystem::path> query_dir_candidates() {
    std::vector<std::filesystem::path> out;
    if (const char* env = std::getenv("VAM_QUERIES_DIR"); env != nullptr && *env != '\0') out.emplace_back(env);
    if (const auto dir = executable_dir(); !dir.empty()) out.push_back(dir.parent_path() / "share" / "vam" / "queries");
#ifdef VAM_SOURCE_QUERIES_DIR
    out.emplace_back(VAM_SOURCE_QUERIES_DIR);
#endif
    return out;
}

/// The first candidate folder holding `file`; when none does, the message lists them.
inline std::string default_query_file(const std::string& file, std::string& error) {
    std::string tried;
    for (const auto& dir : query_dir_candidates()) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(dir / file, ec)) return (dir / file).string();
        tried += (tried.empty() ? "" : ", ") + (dir / file).string();
    }
    error = "no " + file + " found (tried " + (tried.empty() ? std::string("nothing") : tried) +
            "); pass --queries and --optima or set VAM_QUERIES_DIR";
    return {};
}

/// Fills each empty path of `files` ({&path, "queries.csv"}, ...) with the committed
/// file's; the scene files only when `scenes`. False, with the message on stderr after
/// `program`'s name, when one cannot be found.
inline bool default_query_files(const std::vector<std::pair<std::string*, const char*>>& files, bool scenes,
                                const char* program) {
    for (const auto& [path, name] : files) {
        if (!path->empty() || (!scenes && std::string(name).rfind("scene", 0) == 0)) continue;
        std::string error;
        *path = default_query_file(name, error);
        if (path->empty()) {
            std::cerr << program << ": " << error << '\n';
            return false;
        }
    }
    return true;
}

}  // namespace vam::bench
