#include "vam/io/files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include "vam/kinematics/error.hpp"

namespace vam::io {
namespace fs = std::filesystem;

namespace {

/// Where to write: a symlink to a regular file is replaced through its target (so the
/// link survives); any other path as given.
fs::path target_of(const std::string& path) {
    std::error_code ec;
    if (path.rfind("/dev/", 0) != 0 && path.rfind("/proc/", 0) != 0 && fs::is_symlink(fs::symlink_status(path, ec))) {
        const fs::path resolved = fs::canonical(path, ec);
        if (!ec && fs::is_regular_file(fs::status(resolved, ec))) return resolved;
    }
    return fs::path(path);
}

/// The file a path designates, absolute and normalised, to find two outputs on one file.
std::string identity_of(const std::string& path) {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    if (ec) return path;
    const fs::path normal = fs::weakly_canonical(absolute, ec);
    return (ec ? absolute.lexically_normal() : normal).string();
}

/// An existing target that is not a regular file, or a stream named through /dev or
/// /proc (/dev/stdout redirected to a file must append to the shell's open file, not
/// replace it).
bool writes_in_place(const fs::path& target) {
    std::error_code ec;
    const fs::file_status status = fs::status(target, ec);
    if (!fs::exists(status) || fs::is_directory(status)) return false;
    const std::string name = target.string();
    return !fs::is_regular_file(status) || name.rfind("/dev/", 0) == 0 || name.rfind("/proc/", 0) == 0;
}

void write_stream(const fs::path& file, const std::string& content, const std::string& name, bool truncate) {
    std::ofstream out(file, truncate ? std::ios::binary | std::ios::trunc : std::ios::binary);
    if (!out) throw Error(Error::Kind::Io, name, std::string("cannot be written: ") + std::strerror(errno));
    out << content;
    out.flush();
    if (!out) throw Error(Error::Kind::Io, name, "write failed");
}

}  // namespace

void OutputFiles::add(const std::string& path, std::string content, const std::string& what) {
    if (path.empty()) throw Error(Error::Kind::InvalidInput, what, "is an empty path");
    const std::string key = identity_of(path);
    for (const Output& o : outputs_) {
        if (o.key == key) {
            throw Error(Error::Kind::InvalidInput, what,
                        "names the same file as " + o.what + " (" + path + "): two outputs cannot share a path");
        }
    }
    outputs_.push_back({path, key, target_of(path).string(), std::move(content), what});
}

bool OutputFiles::contains(const std::string& path) const {
    const std::string key = identity_of(path);
    for (const Output& o : outputs_) {
        if (o.key == key) return true;
    }
    return false;
}

void OutputFiles::require_distinct(const std::vector<std::pair<std::string, std::string>>& paths) {
    OutputFiles probe;
    for (const auto& [path, what] : paths) {
        if (!path.empty()) probe.add(path, std::string(), what);
    }
}

OutputFiles::~OutputFiles() { discard(); }

void OutputFiles::discard() noexcept {
    for (const auto& [tmp, target] : staged_) {
        std::error_code ec;
        fs::remove(fs::path(tmp), ec);
    }
    staged_.clear();
}

void OutputFiles::commit() {
    stage();
    publish();
}

void OutputFiles::stage() {
    std::vector<Output> outputs = std::move(outputs_);
    outputs_.clear();
    discard();
    try {
        for (std::size_t k = 0; k < outputs.size(); ++k) {
            const Output& o = outputs[k];
            const fs::path target(o.target);
            std::error_code ec;
            if (fs::is_directory(target, ec)) throw Error(Error::Kind::Io, o.path, "cannot be written: is a directory");
            if (writes_in_place(target)) continue;
            fs::path tmp = target;
            tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(k);
            staged_.emplace_back(tmp.string(), target.string());
            write_stream(tmp, o.content, o.path, true);
            // A replaced file keeps its permissions.
            const fs::file_status old = fs::status(target, ec);
            if (!ec && fs::is_regular_file(old)) fs::permissions(tmp, old.permissions(), ec);
        }
        for (const Output& o : outputs) {
            if (writes_in_place(fs::path(o.target))) write_stream(fs::path(o.target), o.content, o.path, false);
        }
    } catch (...) {
        discard();
        throw;
    }
}

void OutputFiles::publish() {
    std::vector<std::pair<std::string, std::string>> staged = std::move(staged_);
    staged_.clear();
    for (std::size_t k = 0; k < staged.size(); ++k) {
        std::error_code ec;
        fs::rename(fs::path(staged[k].first), fs::path(staged[k].second), ec);
        if (ec) {
            for (std::size_t j = k; j < staged.size(); ++j) {
                std::error_code ignored;
                fs::remove(fs::path(staged[j].first), ignored);
            }
            throw Error(Error::Kind::Io, staged[k].second, "cannot be written: " + ec.message());
        }
    }
}

void write_file_atomically(const std::string& path, const std::string& content) {
    OutputFiles files;
    files.add(path, content, path);
    files.commit();
}

}  // namespace vam::io
