// The transactional output writer: every output or none, and a failed commit leaves
// every file that existed before byte-identical and every special file in place.

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_files.hpp"
#include "vam/io/files.hpp"
#include "vam/base/error.hpp"

namespace test_output_files {

namespace fs = std::filesystem;

namespace {

using vam::test::entries;
using vam::test::slurp;
using vam::test::spit;

fs::path scratch(const std::string& name) {
    return vam::test::scratch_dir("test_io", name + "_" + std::to_string(::getpid()));
}

// An output that cannot be written: its folder does not exist.
std::string unwritable(const fs::path& dir) { return (dir / "no-such-folder" / "x.svg").string(); }

vam::Error::Kind commit_error(vam::io::OutputFiles& files) {
    try {
        files.commit();
    } catch (const vam::Error& e) {
        return e.kind();
    }
    FAIL("the commit succeeded");
    return vam::Error::Kind::Internal;
}

}  // namespace

TEST_CASE("OutputFiles writes every output, and leaves no temporary", "[io][outputs]") {
    const fs::path dir = scratch("all");
    spit(dir / "old.json", "ORIGINAL\n");
    vam::io::OutputFiles files;
    files.add((dir / "old.json").string(), "new\n", "--out");
    files.add((dir / "fresh.svg").string(), "<svg/>\n", "--svg");
    files.commit();
    CHECK(slurp(dir / "old.json") == "new\n");
    CHECK(slurp(dir / "fresh.svg") == "<svg/>\n");
    CHECK(entries(dir) == 2);
    CHECK(files.size() == 0);
}

TEST_CASE("A failed commit keeps existing files byte-identical and removes only its temporaries", "[io][outputs]") {
    const fs::path dir = scratch("rollback");
    const std::string original = "ORIGINAL bytes \x01\x02\n";
    spit(dir / "p.json", original);
    for (int order = 0; order < 2; ++order) {
        INFO("failing output " << (order == 0 ? "last" : "first"));
        vam::io::OutputFiles files;
        if (order == 1) files.add(unwritable(dir), "<svg/>", "--svg");
        files.add((dir / "p.json").string(), "replacement", "--out");
        files.add((dir / "new.csv").string(), "a,b\n", "--trajectory");
        if (order == 0) files.add(unwritable(dir), "<svg/>", "--svg");
        CHECK(commit_error(files) == vam::Error::Kind::Io);
        CHECK(slurp(dir / "p.json") == original);
        CHECK_FALSE(fs::exists(dir / "new.csv"));
        CHECK(entries(dir) == 1);
    }
}

TEST_CASE("Special files are written in place and never removed", "[io][outputs]") {
    const fs::path dir = scratch("special");
    const fs::path fifo = dir / "pipe";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    // A character device like /dev/null, made here so that nothing outside is at stake;
    // creating one needs root (CI runs as root).
    const fs::path device = dir / "null";
    const bool have_device = ::mknod(device.c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0;
    if (!have_device) WARN("cannot create a character device here (" << std::strerror(errno) << "): that part is skipped");

    vam::io::OutputFiles failing;
    failing.add(fifo.string(), "never read", "--svg");
    if (have_device) failing.add(device.string(), "to the device", "--trajectory");
    failing.add(unwritable(dir), "x", "--animate");
    CHECK(commit_error(failing) == vam::Error::Kind::Io);
    CHECK(fs::is_fifo(fifo));
    if (have_device) CHECK(fs::is_character_file(device));

    if (have_device) {
        vam::io::OutputFiles ok;
        ok.add(device.string(), "discarded by the device", "--out");
        ok.add((dir / "beside.json").string(), "{}", "--svg");
        ok.commit();
        CHECK(fs::is_character_file(device));
        CHECK(slurp(dir / "beside.json") == "{}");
    }
}

TEST_CASE("A symlink to a regular file survives: the file it names is replaced", "[io][outputs]") {
    const fs::path dir = scratch("symlink");
    spit(dir / "real.json", "old");
    fs::create_symlink("real.json", dir / "link.json");
    vam::io::write_file_atomically((dir / "link.json").string(), "new");
    CHECK(fs::is_symlink(dir / "link.json"));
    CHECK(slurp(dir / "real.json") == "new");
}

TEST_CASE("Two outputs on one file are invalid input naming both options", "[io][outputs][bad-input]") {
    const fs::path dir = scratch("same");
    const std::string a = (dir / "x.json").string(), b = (dir / "." / "x.json").string();
    vam::io::OutputFiles files;
    files.add(a, "1", "--out");
    CHECK(files.contains(b));
    try {
        files.add(b, "2", "--svg");
        FAIL("two outputs on one path were accepted");
    } catch (const vam::Error& e) {
        CHECK(e.kind() == vam::Error::Kind::InvalidInput);
        CHECK(e.field() == "--svg");
        CHECK(std::string(e.what()).find("--out") != std::string::npos);
    }
    CHECK_THROWS_AS(vam::io::OutputFiles::require_distinct({{a, "--out"}, {"", "--svg"}, {b, "--json"}}), vam::Error);
    CHECK_NOTHROW(vam::io::OutputFiles::require_distinct({{a, "--out"}, {"", "--svg"}, {"", "--json"}}));
    CHECK_THROWS_AS(files.add("", "x", "--svg"), vam::Error);
}

TEST_CASE("OutputFiles: stage() writes temporaries only, publish() renames them, an unpublished stage leaves nothing",
          "[io][outputs]") {
    const fs::path dir = scratch("stage");
    spit(dir / "old.txt", "OLD");
    {
        vam::io::OutputFiles files;
        files.add((dir / "old.txt").string(), "NEW", "--a");
        files.add((dir / "fresh.txt").string(), "FRESH", "--b");
        files.stage();
        CHECK(slurp(dir / "old.txt") == "OLD");  // staged, not in place yet
        CHECK_FALSE(fs::exists(dir / "fresh.txt"));
        // old.txt, and the two temporaries where they have names (no O_TMPFILE)
        const int visible = entries(dir);
        CHECK((visible == 1 || visible == 3));
        files.publish();
        CHECK(slurp(dir / "old.txt") == "NEW");
        CHECK(slurp(dir / "fresh.txt") == "FRESH");
    }
    CHECK(entries(dir) == 2);
    {
        vam::io::OutputFiles files;
        files.add((dir / "old.txt").string(), "NEWER", "--a");
        files.stage();
    }  // never published: the destructor removes the temporary
    CHECK(slurp(dir / "old.txt") == "NEW");
    CHECK(entries(dir) == 2);
    // A stage that fails (a missing folder) throws before anything is renamed, and
    // leaves no temporary of the outputs staged before it.
    vam::io::OutputFiles failing;
    failing.add((dir / "old.txt").string(), "NEWEST", "--a");
    failing.add(unwritable(dir), "x", "--svg");
    CHECK_THROWS_AS(failing.stage(), vam::Error);
    CHECK(slurp(dir / "old.txt") == "NEW");
    CHECK(entries(dir) == 2);
}

// A child that writes `bytes` bytes to `target` once, or again and again; it writes a
// byte to the returned pipe when it starts writing (its content ready) and after each commit.
struct Writer {
    pid_t pid;
    int ready;
};
Writer start_writer(const std::string& target, std::size_t bytes, bool forever) {
    int fds[2];
    if (::pipe(fds) != 0) return {-1, -1};
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(fds[0]);
        const std::string content(bytes, 'r');
        do {
            if (::write(fds[1], "w", 1) != 1) ::_exit(1);
            vam::io::write_file_atomically(target, content);
        } while (forever);
        ::_exit(0);
    }
    ::close(fds[1]);
    return {child, fds[0]};
}

void wait_for(const Writer& w) {
    char c;
    while (::read(w.ready, &c, 1) < 0 && errno == EINTR) {
    }
}

bool killed(const Writer& w) {
    ::kill(w.pid, SIGKILL);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    ::close(w.ready);
    return WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_CASE("OutputFiles killed by SIGKILL while writing leaves nothing beside the target", "[io][outputs]") {
    const fs::path dir = scratch("killed");
    const std::string target = (dir / "o.rm").string();
    constexpr std::size_t kBytes = std::size_t{32} << 20;
    // A new target: killed at the first sight of anything in the folder (a named
    // temporary being written, or the target published). Then the folder holds nothing,
    // or the whole target.
    for (int round = 0; round < 2; ++round) {
        fs::remove(target);
        const Writer child = start_writer(target, kBytes, false);
        REQUIRE(child.pid > 0);
        wait_for(child);
        const auto t0 = std::chrono::steady_clock::now();
        while (entries(dir) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2))
            std::this_thread::sleep_for(std::chrono::microseconds(50));
        CHECK(killed(child));
        const int left = entries(dir);
        CHECK(left <= 1);
        if (left == 1) CHECK((fs::exists(target) && fs::file_size(target) == kBytes));
    }
    // An existing target replaced again and again, killed at moments after a commit:
    // the folder holds the whole target alone.
    for (int round = 0; round < 8; ++round) {
        const Writer child = start_writer(target, kBytes, true);
        REQUIRE(child.pid > 0);
        wait_for(child);
        wait_for(child);  // one commit done, the next one begun
        std::this_thread::sleep_for(std::chrono::milliseconds(1 + 3 * round));
        CHECK(killed(child));
        CHECK(entries(dir) == 1);
        CHECK((fs::exists(target) && fs::file_size(target) == kBytes));
    }
}

}  // namespace test_output_files
