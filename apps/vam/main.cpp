// vam: the command-line front end of the library (docs/conventions.md section 6).
// Exit status: 0 success; 2 no path within the budget; 3 invalid input; 1 I/O or
// internal failure. Errors are mapped to statuses here and nowhere else.

#include <iostream>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "cli_output.hpp"
#include "commands.hpp"
#include "suggest.hpp"
#include "vam/base/error.hpp"

namespace {

constexpr int kExitInvalidInput = 3;
constexpr int kExitFailure = 1;

int exit_status(const vam::Error& error) {
    return error.kind() == vam::Error::Kind::InvalidInput ? kExitInvalidInput : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"vam: kinetostatic analysis and mode-switching motion planning of the 3-RRR "
                 "variable actuated mechanism"};
    app.require_subcommand(0, 1);
    // --version prints the project's version (CMake's project(VERSION)); --quiet may be
    // given before or after the subcommand (fallthrough).
    app.set_version_flag("--version", std::string("vam ") + VAM_VERSION, "Print the version and exit");
    bool quiet = false;
    app.add_flag("-q,--quiet", quiet, "No summary line or progress; errors and warnings are still printed");
    app.fallthrough();
    vam::cli::Job job;
    vam::cli::register_commands(app, job);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ExtrasError&) {
        std::cerr << "vam: invalid input: " << vam::cli::unknown_arguments_message(app) << "\n";
        return kExitInvalidInput;
    } catch (const CLI::ParseError& e) {
        std::cerr << "vam: invalid input: " << e.what() << "\n";
        return kExitInvalidInput;
    }

    vam::cli::set_quiet(quiet);
    if (!job) {
        std::cerr << app.help();
        return kExitInvalidInput;
    }
    try {
        const int status = job();
        // Output that never reached stdout (a full disk, a closed pipe) is a failure.
        std::cout.flush();
        if (!std::cout) throw vam::Error(vam::Error::Kind::Io, "stdout", "write failed");
        return status;
    } catch (const vam::Error& e) {
        std::cerr << "vam: " << (e.kind() == vam::Error::Kind::InvalidInput ? "invalid input: " : "error: ")
                  << e.what() << "\n";
        return exit_status(e);
    } catch (const std::bad_alloc&) {
        std::cerr << "vam: error: out of memory\n";
        return kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << "vam: internal error: " << e.what() << "\n";
        return kExitFailure;
    }
}
