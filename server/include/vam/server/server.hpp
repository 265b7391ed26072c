#pragma once
// `vam serve`: the mechanism and its planner behind a JSON API and one built-in page
// (docs/conventions.md section 12, docs/serve.md). The handlers parse a request, call the
// library functions the CLI calls and write the documents vam::io writes.

#include <cstddef>
#include <memory>
#include <string>

#include "vam/kinematics/geometry.hpp"
#include "vam/kinematics/scene.hpp"

namespace vam::server {

/// What the server serves and its bounds; every limit is a named setting.
struct ServerSettings {
    std::string host = "127.0.0.1";  ///< loopback unless asked otherwise: there is no authentication
    int port = 8080;                 ///< 0: any free port
    std::size_t max_body_bytes = std::size_t{1} << 20;  ///< larger bodies: 413
    double max_plan_time_s = 10.0;   ///< a plan request's "time" above this: 400
    int max_grid = 1001;             ///< a map's "grid" above this: 400
    long long max_iterations = 200000;  ///< a plan request's "iterations" above this: 400
    std::size_t max_poses = 100000;  ///< poses of one indices request
    double plan_wait_s = 2.0;        ///< a plan waits this long for the running one, then 503
    int threads = 16;                ///< requests served at once
    Mechanism mechanism;             ///< the geometry in use
    std::shared_ptr<const Scene> scene;  ///< null: no scene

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
    void stop();
    /// "http://host:port/" once bound.
    std::string url() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vam::server
