#include "vam/io/files.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "vam/base/error.hpp"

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

// Named temporaries to remove on SIGINT or SIGTERM: a fixed table of strings (a signal
// handler may neither allocate nor lock), each slot taken by an atomic exchange.
constexpr int kTemporarySlots = 64;
std::atomic<char*> g_named_temporaries[kTemporarySlots];
struct sigaction g_previous_sigint, g_previous_sigterm;

extern "C" void vam_io_remove_temporaries_on_signal(int sig) {
    for (std::atomic<char*>& slot : g_named_temporaries) {
        if (char* path = slot.exchange(nullptr)) ::unlink(path);  // the string is left: the process is ending
    }
    // The signal's previous disposition (the default: the process ends by the signal).
    ::sigaction(sig, sig == SIGINT ? &g_previous_sigint : &g_previous_sigterm, nullptr);
    ::raise(sig);
}

/// Installs the handler once for each of SIGINT and SIGTERM that is not ignored.
void install_temporary_cleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        struct sigaction action {};
        action.sa_handler = vam_io_remove_temporaries_on_signal;
        sigemptyset(&action.sa_mask);
        for (const auto& [sig, previous] : {std::pair<int, struct sigaction*>{SIGINT, &g_previous_sigint},
                                            std::pair<int, struct sigaction*>{SIGTERM, &g_previous_sigterm}}) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
            *previous = old;
            ::sigaction(sig, &action, nullptr);
        }
    });
}

/// Registers a named temporary for removal on a signal (not when all the slots are taken).
void register_temporary(const std::string& path) {
    install_temporary_cleanup();
    char* copy = ::strdup(path.c_str());
    if (!copy) return;
    for (std::atomic<char*>& slot : g_named_temporaries) {
        char* expected = nullptr;
        if (slot.compare_exchange_strong(expected, copy)) return;
    }
    std::free(copy);
}

void unregister_temporary(const std::string& path) {
    for (std::atomic<char*>& slot : g_named_temporaries) {
        char* p = slot.load();
        if (p && path == p && slot.compare_exchange_strong(p, nullptr)) {
            std::free(p);
            return;
        }
    }
}

/// An anonymous file in `folder` open for writing, or -1 where the system has none
/// (O_TMPFILE unsupported by the kernel or the file system, or no /proc to link it by).
int open_anonymous(const fs::path& folder) {
#ifdef O_TMPFILE
    const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd < 0) return -1;
    if (::access(("/proc/self/fd/" + std::to_string(fd)).c_str(), F_OK) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
#else
    (void)folder;
    return -1;
#endif
}

void write_all(int fd, const std::string& content, const std::string& name) {
    const char* p = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw Error(Error::Kind::Io, name, std::string("write failed: ") + std::strerror(errno));
        p += n;
        left -= static_cast<std::size_t>(n);
    }
}

/// Gives anonymous file `fd` the name `target`: directly when nothing is there, else by a
/// temporary name renamed over it (a link cannot replace a file). Returns an error text.
std::string link_into_place(int fd, const std::string& target, std::size_t k) {
    const std::string proc = "/proc/self/fd/" + std::to_string(fd);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, target.c_str(), AT_SYMLINK_FOLLOW) == 0) return {};
    if (errno != EEXIST) return std::strerror(errno);
    // A file is there: the data goes to disk while the file is still anonymous, since a
    // file system may flush a file renamed over another (ext4 does), and a kill during
    // that flush would leave the temporary name behind.
    ::fdatasync(fd);
    const std::string tmp = target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(k);
    ::unlink(tmp.c_str());  // a leftover of a killed process with this pid
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) != 0) return std::strerror(errno);
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(tmp.c_str());
        return why;
    }
    return {};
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
    for (const Staged& s : staged_) {
        if (s.fd >= 0) {
            ::close(s.fd);  // an anonymous file vanishes with its last descriptor
        } else {
            std::error_code ec;
            fs::remove(fs::path(s.tmp), ec);
            unregister_temporary(s.tmp);
        }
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
            // A replaced file keeps its permissions.
            const fs::file_status old = fs::status(target, ec);
            const bool keep_mode = !ec && fs::is_regular_file(old);
            const int fd = open_anonymous(target.parent_path());
            if (fd >= 0) {
                staged_.push_back({fd, std::string(), target.string()});
                write_all(fd, o.content, o.path);
                if (keep_mode) ::fchmod(fd, static_cast<mode_t>(old.permissions()));
                continue;
            }
            fs::path tmp = target;
            tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(k);
            register_temporary(tmp.string());
            staged_.push_back({-1, tmp.string(), target.string()});
            write_stream(tmp, o.content, o.path, true);
            if (keep_mode) fs::permissions(tmp, old.permissions(), ec);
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
    std::vector<Staged> staged = std::move(staged_);
    staged_.clear();
    for (std::size_t k = 0; k < staged.size(); ++k) {
        std::string error;
        if (staged[k].fd >= 0) {
            error = link_into_place(staged[k].fd, staged[k].target, k);
            ::close(staged[k].fd);
            staged[k].fd = -1;
        } else {
            std::error_code ec;
            fs::rename(fs::path(staged[k].tmp), fs::path(staged[k].target), ec);
            if (ec) error = ec.message();
            unregister_temporary(staged[k].tmp);
            staged[k].tmp.clear();
        }
        if (!error.empty()) {
            for (std::size_t j = k; j < staged.size(); ++j) {
                if (staged[j].fd >= 0) ::close(staged[j].fd);
                if (!staged[j].tmp.empty()) {
                    std::error_code ignored;
                    fs::remove(fs::path(staged[j].tmp), ignored);
                    unregister_temporary(staged[j].tmp);
                }
            }
            throw Error(Error::Kind::Io, staged[k].target, "cannot be written: " + error);
        }
    }
}

void write_file_atomically(const std::string& path, const std::string& content) {
    OutputFiles files;
    files.add(path, content, path);
    files.commit();
}

}  // namespace vam::io
