// vam serve: the JSON API and the page of vam::server (docs/conventions.md section 12) until
// SIGINT or SIGTERM, which end it with status 0.

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <pthread.h>

#include "cli_output.hpp"
#include "commands.hpp"
#include "option_limits.hpp"
#include "vam/requests/plan.hpp"
#include "vam/requests/values.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/server/server.hpp"

namespace vam::cli {
namespace {

struct ServeArgs {
    CommonOptions common;
    server::ServerSettings settings;
    std::string roadmap;  // a prepared roadmap file (vam roadmap build)
    CLI::App* command = nullptr;
};

int run_serve(ServeArgs& a) {
    server::ServerSettings& s = a.settings;
    s.mechanism = load_mechanism(a.common);
    s.scene = load_scene(a.common);
    if (!a.roadmap.empty()) {
        // As `vam plan --roadmap`: the geometry and scene not given are the file's; a given
        // geometry must be the file's, another scene repairs the roadmap for it
        // (docs/conventions.md section 13).
        const auto file = std::make_shared<const planner::PreparedRoadmap>(planner::PreparedRoadmap::load(a.roadmap));
        if (a.command->count("--geometry") == 0) s.mechanism = file->settings().mechanism;
        if (a.command->count("--scene") == 0) s.scene = file->settings().scene;
        PlanningSettings wanted = file->settings();
        wanted.mechanism = s.mechanism;
        wanted.scene = s.scene;
        const requests::RoadmapForScene r = requests::roadmap_for_scene(file, wanted, "--roadmap", a.roadmap);
        if (r.repair && !quiet())
            std::cerr << "roadmap: " << a.roadmap << " " << requests::describe_repair(*r.repair, r.poses) << "\n";
        s.roadmap = r.roadmap;
        s.roadmap_source = a.roadmap;
        if (r.repair) s.roadmap_repair = std::make_shared<const planner::RoadmapRepair>(*r.repair);
        s.roadmap_file_poses = r.poses;
    }
    // Every plan request reads the geometry's actuator limits against the options' bounds
    // (requests::read_timing): a geometry each plan would refuse is refused at start-up.
    requests::read_timing(requests::OptionValues("plan", requests::Spelling::Cli, true, false), false,
                          &s.mechanism.geometry());
    // SIGINT and SIGTERM are taken by sigwait below, in this thread only: blocked
    // before the server's threads start, so they inherit the mask.
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    try {
        s.validate();
    } catch (const Error& e) {  // name the flag the user typed, not the setting
        const std::string flag = e.field() == "max_body_bytes"    ? "--max-body"
                                 : e.field() == "max_plan_time_s" ? "--max-plan-time"
                                 : e.field() == "roadmap"         ? "--roadmap"
                                 : e.field() == "plan_wait_s"     ? "--plan-wait"
                                 : e.field() == "threads"         ? "--threads"
                                 : e.field() == "host"            ? "--host"
                                 : e.field() == "request_timeout_s" ? "--request-timeout"
                                 : e.field() == "request_memory_mb" ? "--request-memory"
                                                                  : e.field();
        throw Error(e.kind(), flag, e.reason());
    }
    if (s.host != "127.0.0.1" && s.host != "localhost" && s.host != "::1") {
        std::cerr << "vam serve: warning: listening on " << s.host
                  << ": there is no authentication, anyone who can reach it can use it\n";
    }
    server::Server server(s);
    server.bind();
    std::cout << server.url() << std::endl;  // flushed: a caller reads the URL to connect
    bool served = true;
    std::atomic<bool> done{false};
    std::thread serving([&] {
        served = server.run();
        done = true;
    });
    int signal = 0;
    sigwait(&stop_signals, &signal);
    // A signal that comes before the server listens would find nothing to stop: retry.
    while (!done) {
        server.stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    serving.join();
    if (!served) throw Error(Error::Kind::Io, s.host, "the server's socket failed");
    return 0;
}

}  // namespace

void add_serve_command(CLI::App& app, Job& job) {
    auto a = std::make_shared<ServeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "serve", "Serve the mechanism and its planner in a browser: one page and a JSON API (docs/serve.md), until "
                 "SIGINT or SIGTERM");
    cmd->add_option("--host", a->settings.host, "Address to listen on, not empty (anything but loopback: no authentication); a request's Host must name it or loopback")
        ->capture_default_str();
    cmd->add_option("--port", a->settings.port, "Port (0: any free port)")->capture_default_str();
    cmd->add_option("--geometry", a->common.geometry_path, "Geometry file (JSON, docs/conventions.md section 1)");
    add_scene_option(*cmd, a->common);
    cmd->add_option("--max-body", a->settings.max_body_bytes, "Largest request body in bytes (larger: 413)")
        ->capture_default_str();
    cmd->add_option("--max-plan-time", a->settings.max_plan_time_s, "Largest planning time a request may ask, and the longest any plan runs (one with iterations too), seconds")
        ->capture_default_str();
    cmd->add_option("--plan-wait", a->settings.plan_wait_s,
                    "How long a plan waits for the running one (plans from scratch run one at a time), seconds; then 503")
        ->capture_default_str();
    cmd->add_option("--threads", a->settings.threads,
                    "Requests served at once (an open keep-alive connection or a waiting plan holds one)")
        ->capture_default_str();
    cmd->add_option("--request-timeout", a->settings.request_timeout_s,
                    "A request must arrive whole within this many seconds of its first byte (else 408), and its "
                    "answer be sent within as long")
        ->capture_default_str();
    cmd->add_option("--request-memory", a->settings.request_memory_mb,
                    "Memory for the indices, maps and bodies answered at once, MB, estimated from their sizes; a "
                    "request that does not fit waits --plan-wait, then 503")
        ->capture_default_str();
    cmd->add_option("--roadmap", a->roadmap,
                    "Answer plans from a prepared roadmap file (vam roadmap build); its geometry and scene are used "
                    "unless --geometry or --scene is given; a --geometry must be the file's, another --scene "
                    "repairs the roadmap for it at start-up");
    apply_option_limits(*cmd);  // the table's bounds, decimal digits only
    a->command = cmd;
    cmd->callback([a, &job] { job = [a] { return run_serve(*a); }; });
}

}  // namespace vam::cli
