#pragma once
// `vam serve`: the mechanism and its planner behind a JSON API and one built-in page
// (docs/conventions.md section 12, docs/serve.md). The handlers parse a request, call the
// library functions the CLI calls and write the documents vam::io writes.

#include <cstddef>
#include <memory>
#include <string>

#include "vam/kinematics/geometry.hpp"
#include "vam/collision/scene.hpp"

namespace vam::planner {
class PreparedRoadmap;
struct RoadmapRepair;
}

namespace vam::server {

/// What the server serves and its bounds; every limit is a named setting.
struct ServerSettings {
    /// Loopback unless asked otherwise: there is no authentication. Not empty. A
    /// request's Host header must name it, or loopback (127.0.0.1, localhost, ::1);
    /// with a wildcard (0.0.0.0, ::) also any address literal or this machine's name.
    std::string host = "127.0.0.1";
    int port = 8080;                 ///< 0: any free port
    std::size_t max_body_bytes = std::size_t{1} << 20;  ///< larger bodies: 413
    double max_plan_time_s = 10.0;   ///< a plan request's "time" above this: 400
    int max_grid = 1001;             ///< a map's "grid" above this: 400
    long long max_iterations = 200000;  ///< a plan request's "iterations" above this: 400
    /// Poses of one indices request; an answer takes about 5 KB of memory per pose
    /// while it is built (docs/serve.md).
    std::size_t max_poses = 10000;
    /// Memory for the indices, maps and bodies being answered at once, in megabytes
    /// (10^6 bytes), as estimated from their sizes before the work starts; a request
    /// that does not fit waits up to plan_wait_s for the others, then is 503; one larger
    /// than the whole budget runs alone.
    double request_memory_mb = 128.0;
    /// A request's line, headers and body must all arrive within this many seconds of
    /// its first byte (else 408 and the connection is closed), and its answer must be
    /// sent within as long: a client trickling bytes cannot hold a thread.
    double request_timeout_s = 10.0;
    /// A plan from scratch waits this long for the running ones (one at a time: plan()
    /// seeds OMPL's process-wide generator), then is 503; the default is the default
    /// cap on a plan's time, so a plan waits out at least one longest plan.
    double plan_wait_s = 10.0;
    /// Requests served at once. A keep-alive connection holds a thread while it is open
    /// and a plan holds one while it waits, so this is well above the clients expected
    /// (a browser opens up to six connections).
    int threads = 64;
    Mechanism mechanism;             ///< the geometry in use
    std::shared_ptr<const Scene> scene;  ///< null: no scene
    /// A prepared roadmap (docs/planner.md): plans are its queries, and the index and
    /// thresholds of the table, the map and the plans are those it was built for. Its
    /// mechanism and scene must be `mechanism` and `scene` (validate() names the first
    /// difference). Null: every plan is planned from scratch.
    std::shared_ptr<const planner::PreparedRoadmap> roadmap;
    std::string roadmap_source = "roadmap";  ///< its file, for messages
    /// When `roadmap` was repaired at start-up for the served scene (vam serve --roadmap
    /// --scene): what the repair did, out of `roadmap_file_poses`, which every plan's
    /// answer carries as "roadmap_repair", as `vam plan --roadmap --scene`'s plan.json does.
    std::shared_ptr<const planner::RoadmapRepair> roadmap_repair;
    std::size_t roadmap_file_poses = 0;

    /// Throws vam::Error naming the setting.
    void validate() const;
};

/// Serves until stop(). Not copyable; stop() may be called from any thread.
class Server {
public:
    explicit Server(ServerSettings settings);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// Binds host:port; returns the port bound (the chosen one for port 0). Throws
    /// vam::Error(Io) when the address cannot be bound.
    int bind();
    /// Serves on the bound socket until stop(); returns false on a socket failure.
    bool run();
    /// Stops serving: running plans are cancelled, waiting ones answer 503, requests
    /// being read or queued are dropped; run() returns once the threads have ended.
    void stop();
    /// "http://host:port/" once bound.
    std::string url() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vam::server
