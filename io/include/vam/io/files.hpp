#pragma once
// Writing output files with the guarantee every front end (the vam program, the Python
// module, the benchmarks) gives its users: a command's outputs are written all together
// or not at all (docs/conventions.md section 6). Inputs are read by
// vam/base/input_file.hpp.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace vam::io {

/// The outputs of one command, written as one transaction.
///
/// commit() writes each regular-file target to a temporary file beside it and, only
/// once every one is complete, renames them into place. The temporary is anonymous
/// where the system allows (Linux's O_TMPFILE: a file in the target's folder with no
/// name, given one only when it is published, by linkat through /proc/self/fd), so that
/// a process killed while writing, even by SIGKILL, leaves nothing beside the target.
/// Elsewhere it is named `TARGET.tmp.PID.K`, and removed on SIGINT and SIGTERM (the
/// signal's previous disposition then runs) and on every failure; only SIGKILL leaves
/// one. On a failure it removes its own
/// temporaries and nothing else: a file that existed before keeps its bytes, and a
/// device, FIFO or symlink'd special file is never removed. A target that exists and
/// is not a regular file (/dev/stdout, a FIFO, a character device) cannot be replaced
/// by a rename, so it is written in place, after every temporary is complete and before
/// the renames. Symlinks to regular files are followed: the file they name is replaced.
class OutputFiles {
public:
    /// Queues `content` for `path`. `what` names the option that asked for it (e.g.
    /// "--svg") in messages. Throws InvalidInput when the path is empty, or when it names
    /// the same file as an output already queued (two outputs on one path).
    void add(const std::string& path, std::string content, const std::string& what);

    /// Whether an output for `path` (the same file) is already queued.
    bool contains(const std::string& path) const;

    /// Throws InvalidInput when two of the (path, option) pairs name the same file (empty
    /// paths are skipped): lets a command refuse its flags before doing any work.
    static void require_distinct(const std::vector<std::pair<std::string, std::string>>& paths);

    OutputFiles() = default;
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;
    ~OutputFiles();  ///< removes temporaries staged and never published

    /// Writes every queued output or none; throws vam::Error(Io) naming the path that
    /// failed. Outputs are committed once; the queue is empty afterwards. The same as
    /// stage() then publish().
    void commit();

    /// The first half of commit(): writes every temporary and every in-place target,
    /// so that every failure but a rename's (a missing folder, a full disk, a target
    /// that is a folder) is found before a command says what it wrote. Nothing is
    /// renamed yet; on a failure the temporaries are removed and the error thrown.
    void stage();
    /// The second half: renames the staged temporaries into place (all but a failing
    /// one and those after it, whose temporaries are removed; throws naming it).
    void publish();
    /// Removes the staged temporaries without publishing them.
    void discard() noexcept;

    std::size_t size() const noexcept { return outputs_.size(); }

private:
    struct Output {
        std::string path;
        std::string key;     // the absolute, normalised path, to find duplicates
        std::string target;  // where it is written (a symlink's regular file, else path)
        std::string content;
        std::string what;
    };
    struct Staged {
        int fd = -1;          // an anonymous temporary's descriptor, or -1
        std::string tmp;      // a named temporary's path (when fd is -1)
        std::string target;
    };
    std::vector<Output> outputs_;
    std::vector<Staged> staged_;
};

/// Writes one output as a transaction of one (see OutputFiles).
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace vam::io
