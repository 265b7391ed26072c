// The routes of `vam serve` (docs/conventions.md section 12): each handler parses with
// requests.hpp, calls the library and writes a vam::io document. Errors: vam::Error
// InvalidInput is 400 with {"error": message}, the message the CLI prints.

#include "vam/server/server.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "assets.hpp"
#include "requests.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/pose_documents.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/kinematics/json_document.hpp"
#include "vam/kinematics/error.hpp"
#include "vam/kinematics/indices.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/requests/plan.hpp"
#include "vam/trajectory/trajectory.hpp"

namespace vam::server {
namespace {

// With the charset named, cpp-httplib (0.11) does not compress the answer: it would
// answer a browser's "Accept-Encoding: br" with Brotli at its highest quality, which
// took 0.55 s for a 200-node map that takes 15 ms to compute (docs/serve.md).
constexpr const char* kJson = "application/json; charset=utf-8";
constexpr std::size_t kMaxPlayerSamples = 600;  // the page's player needs no more
constexpr std::size_t kKeepAliveRequests = 100;  // requests per keep-alive connection

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
    res.status = status;
    // A message may quote the request's bytes: invalid UTF-8 is replaced, never thrown on.
    res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), kJson);
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    send_json(res, status, {{"error", message}});
}

const char* status_message(int status) {
    switch (status) {
        case 404: return "not found";
        case 405: return "method not allowed";
        case 413: return "request body too large";
        case 503: return "busy";
        default: return "request failed";
    }
}

/// The actuated joints' rates q_dot = K t (Eq. 8, t the platform's twist) of the samples
/// io::trajectory_samples keeps at `stride`, as "qd_deg_s", and their torques as
/// "torque" when the trajectory has them (docs/dynamics.md).
void add_rates_and_torques(nlohmann::json& samples, const Mechanism& mechanism, const Trajectory& trajectory,
                           std::size_t stride) {
    nlohmann::json rates = nlohmann::json::array(), torques = nlohmann::json::array();
    auto add = [&](const TrajectorySample& s) {
        Posture posture;
        std::optional<Eigen::Matrix3d> k;
        if (inverse_kinematics(mechanism, s.pose, posture)) k = actuated_rates_jacobian(mechanism, posture, s.mode);
        // Never expected: every sample was re-checked valid in its mode.
        if (!k) throw Error(Error::Kind::Internal, "trajectory", "a sample is unreachable or at a serial singularity");
        const Eigen::Vector3d q_dot = *k * Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]);
        rates.push_back({rad_to_deg(q_dot[0]), rad_to_deg(q_dot[1]), rad_to_deg(q_dot[2])});
        torques.push_back(s.torque);
    };
    const std::size_t n = trajectory.samples.size();
    for (std::size_t i = 0; i < n; i += stride) add(trajectory.samples[i]);
    if (n > 0 && (n - 1) % stride != 0) add(trajectory.samples[n - 1]);
    samples["qd_deg_s"] = rates;
    if (trajectory.has_torques()) samples["torque"] = torques;
}

/// The settings plans start from: the served mechanism and scene with the CLI's defaults,
/// or a prepared roadmap's index, thresholds, margins and check step.
PlanningSettings base_settings(const ServerSettings& s) {
    PlanningSettings base = s.roadmap ? s.roadmap->settings() : PlanningSettings{};
    base.mechanism = s.mechanism;
    base.scene = s.scene;
    base.switch_cost = PlanningSettings{}.switch_cost;
    return base;
}

}  // namespace

void ServerSettings::validate() const {
    if (port < 0 || port > 65535) throw_invalid("port", "must be 0 (any free port) to 65535, got " + std::to_string(port));
    if (max_body_bytes == 0) throw_invalid("max_body_bytes", "must be a positive number of bytes, got 0");
    if (!std::isfinite(max_plan_time_s) || !(max_plan_time_s > 0.0)) {
        throw_invalid("max_plan_time_s", "must be a positive number of seconds, got " + io::format_double(max_plan_time_s));
    }
    if (!std::isfinite(plan_wait_s) || plan_wait_s < 0.0) {
        throw_invalid("plan_wait_s", "must be a number of seconds >= 0, got " + io::format_double(plan_wait_s));
    }
    if (max_grid < 10) throw_invalid("max_grid", "must be at least 10");
    if (threads < 1 || threads > 1024) {
        throw_invalid("threads", "must be 1 to 1024, got " + std::to_string(threads));
    }
    if (scene) scene->validate();
    if (roadmap) {
        const std::string difference = roadmap->difference(base_settings(*this));
        if (!difference.empty()) throw_invalid("roadmap", roadmap_source + ": " + difference);
    }
}

struct Server::Impl {
    ServerSettings settings;
    PlanningSettings base;    // what plans start from (base_settings)
    ModeEvaluator evaluator;  // the CLI's defaults (J index, thresholds 0.15 and 75 deg) or the roadmap's
    std::timed_mutex plan_mutex;  // plan() seeds OMPL's process-wide generator: one at a time
    httplib::Server http;
    int port = -1;
    int listen_socket = -1;  // the socket being bound (httplib keeps it private)

    explicit Impl(ServerSettings s)
        : settings(std::move(s)),
          base(base_settings(settings)),
          evaluator(base.mechanism, base.index, base.thresholds, base.scene) {
        routes();
    }

    /// Runs `handler`, mapping the library's errors to statuses.
    template <typename F>
    static void guarded(httplib::Response& res, F&& handler) {
        try {
            handler();
        } catch (const Error& e) {
            send_error(res, e.kind() == Error::Kind::InvalidInput ? 400 : 500, e.what());
        } catch (const nlohmann::json::exception& e) {
            send_error(res, 400, std::string("request body: ") + e.what());
        } catch (const std::bad_alloc&) {
            send_error(res, 503, "out of memory");
        } catch (const std::exception& e) {
            send_error(res, 500, std::string("internal error: ") + e.what());
        }
    }

    void indices(const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            const IndicesRequest r = parse_indices_request(req.body, settings);
            std::optional<ModeEvaluator> own;
            send_json(res, 200, io::indices_document(evaluator_for(r.scene, own), r.poses, r.mode));
        });
    }

    /// The served evaluator, or one for a request's own scene (the page's edited scene),
    /// kept in `own`.
    const ModeEvaluator& evaluator_for(const std::shared_ptr<const Scene>& scene,
                                       std::optional<ModeEvaluator>& own) const {
        if (!scene) return evaluator;
        return own.emplace(base.mechanism, base.index, base.thresholds, scene);
    }

    void map(const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            const MapRequest r = req.method == "POST" ? parse_map_body(req.body, settings)
                                                      : parse_map_request(req.params, settings);
            std::optional<ModeEvaluator> own;
            send_json(res, 200, io::valid_mode_map_document(evaluator_for(r.scene, own), r.phi, r.grid));
        });
    }

    /// POST /api/plan: the body's keys are the request layer's options (the Python
    /// module's names); the layer checks, plans and writes plan.json, and a solved plan
    /// is timed with its samples for the page's player.
    void plan(const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            const nlohmann::json body = parse_json_object(req.body, "request body");
            requests::OptionValues values("plan", requests::Spelling::Python, false, false);
            for (auto it = body.begin(); it != body.end(); ++it) values.set_by_name(it.key(), it.value(), requests::kServer);
            requests::PlanContext context;
            context.front_end = requests::kServer;
            context.base = base;
            context.roadmap = settings.roadmap;
            context.roadmap_source = settings.roadmap_source;
            context.max_time_s = settings.max_plan_time_s;
            context.max_time_flag = "--max-plan-time";
            context.max_iterations = settings.max_iterations;
            context.demonstration_without_ends = false;
            context.always_timed = true;
            const requests::PlanJob job = requests::read_plan_job(values, context);
            std::optional<requests::PlanOutcome> outcome;
            if (job.roadmap) {
                outcome = requests::run_plan_job(job);  // queries on a roadmap may run at once
            } else {
                // plan() seeds OMPL's process-wide generator: one at a time, waiting at
                // most settings.plan_wait_s for the running one.
                std::unique_lock<std::timed_mutex> lock(plan_mutex, std::defer_lock);
                const auto wait = std::chrono::duration<double>(settings.plan_wait_s);
                if (!lock.try_lock_for(std::chrono::duration_cast<std::chrono::milliseconds>(wait))) {
                    send_error(res, 503, "busy: another plan is running; try again");
                    return;
                }
                outcome = requests::run_plan_job(job);
            }
            nlohmann::json doc = std::move(outcome->document);
            std::vector<std::string> warnings;
            for (const requests::OptionWarning& w : job.warnings) warnings.push_back(w.text);
            if (!warnings.empty()) doc["warnings"] = warnings;
            if (outcome->trajectory) {
                const Trajectory& trajectory = *outcome->trajectory;
                const std::size_t stride = trajectory.samples.size() / kMaxPlayerSamples + 1;
                doc["trajectory"]["samples"] = io::trajectory_samples(trajectory, stride);
                add_rates_and_torques(doc["trajectory"]["samples"], job.request.settings.mechanism, trajectory, stride);
            }
            send_json(res, 200, doc);
        });
    }

    void routes() {
        http.Post("/api/indices", [this](const httplib::Request& q, httplib::Response& r) { indices(q, r); });
        http.Get("/api/map", [this](const httplib::Request& q, httplib::Response& r) { map(q, r); });
        http.Post("/api/map", [this](const httplib::Request& q, httplib::Response& r) { map(q, r); });
        http.Post("/api/plan", [this](const httplib::Request& q, httplib::Response& r) { plan(q, r); });
        http.Get("/api/geometry", [this](const httplib::Request&, httplib::Response& r) {
            r.set_content(settings.mechanism.geometry().to_json(), kJson);
        });
        http.Get("/api/scene", [this](const httplib::Request&, httplib::Response& r) {
            r.set_content(settings.scene ? settings.scene->to_json() : Scene{}.to_json(), kJson);
        });
        for (std::size_t i = 0; i < kAssetCount; ++i) {
            const Asset& a = kAssets[i];
            http.Get(a.path, [&a](const httplib::Request&, httplib::Response& r) {
                r.set_content(reinterpret_cast<const char*>(a.data), a.size, a.content_type);
            });
        }
        // The wrong method on a known path is 405, with the methods it takes.
        const std::pair<const char*, const char*> allowed[] = {
            {"/api/indices", "POST"}, {"/api/map", "GET, POST"},   {"/api/plan", "POST"},
            {"/api/geometry", "GET"}, {"/api/scene", "GET"}};
        for (const auto& [path, method] : allowed) {
            const std::string allow = method;
            auto refuse = [allow](const httplib::Request&, httplib::Response& r) {
                r.set_header("Allow", allow);
                send_error(r, 405, "method not allowed; use " + allow);
            };
            if (allow.find("GET") == std::string::npos) http.Get(path, refuse);
            if (allow.find("POST") == std::string::npos) http.Post(path, refuse);
            http.Put(path, refuse);
            http.Delete(path, refuse);
            http.Patch(path, refuse);
        }
        // Statuses httplib sets itself (404, 413, ...) get the same JSON body.
        http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& r) {
            if (r.body.empty()) send_error(r, r.status, status_message(r.status));
            return httplib::Server::HandlerResponse::Handled;
        }));
        // httplib's default also sets SO_REUSEPORT, which would let a second server share
        // a port in use; SO_REUSEADDR alone only lets a restart reuse it at once.
        http.set_socket_options([this](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<void*>(&yes), sizeof yes);
            // httplib writes a response's headers and body apart: without this, Nagle's
            // algorithm holds the body for the client's delayed ACK (40 ms) on a
            // keep-alive connection. Accepted sockets inherit it.
            setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, reinterpret_cast<void*>(&yes), sizeof yes);
            listen_socket = sock;
        });
        http.set_payload_max_length(settings.max_body_bytes);
        // httplib closes a keep-alive connection after 5 requests by default: a page
        // dragging P would reconnect every fifth update (about 10 ms in Chromium).
        http.set_keep_alive_max_count(kKeepAliveRequests);
        http.new_task_queue = [n = settings.threads] { return new httplib::ThreadPool(static_cast<std::size_t>(n)); };
    }
};

Server::Server(ServerSettings settings) {
    settings.validate();
    planner::set_log_level(planner::LogLevel::Warn);
    impl_ = std::make_unique<Impl>(std::move(settings));
}

Server::~Server() { stop(); }

int Server::bind() {
    const ServerSettings& s = impl_->settings;
    impl_->port = s.port == 0 ? impl_->http.bind_to_any_port(s.host)
                              : (impl_->http.bind_to_port(s.host, s.port) ? s.port : -1);
    if (impl_->port < 0) {
        throw Error(Error::Kind::Io, s.host + ":" + std::to_string(s.port), "cannot listen on this address");
    }
    // httplib listens with a backlog of 5: a burst of connections beyond the workers
    // would overflow it and wait for TCP retransmissions. Listening again raises it.
    if (impl_->listen_socket >= 0) ::listen(impl_->listen_socket, SOMAXCONN);
    return impl_->port;
}

bool Server::run() { return impl_->http.listen_after_bind(); }

void Server::stop() {
    if (impl_) impl_->http.stop();
}

std::string Server::url() const {
    const std::string& host = impl_->settings.host;
    const bool v6 = host.find(':') != std::string::npos;
    return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace vam::server
