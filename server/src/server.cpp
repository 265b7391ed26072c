// The routes of `vam serve` (docs/conventions.md section 12): each handler parses with
// requests.hpp, calls the library and writes a vam::io document. Errors: vam::Error
// InvalidInput is 400 with {"error": message}, the message the CLI prints.

#include "vam/server/server.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <arpa/inet.h>
#include <malloc.h>
#include <poll.h>
#include <unistd.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "assets.hpp"
#include "deflection.hpp"
#include "options_document.hpp"
#include "forward.hpp"
#include "requests.hpp"
#include "vam/io/number_format.hpp"
#include "vam/io/plan_document.hpp"
#include "vam/io/payload_map_document.hpp"
#include "vam/io/pose_documents.hpp"
#include "vam/io/roadmap_repair_document.hpp"
#include "vam/io/trajectory_document.hpp"
#include "vam/base/json_document.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"
#include "vam/kinematics/jacobian.hpp"
#include "vam/base/deadline.hpp"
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
        case 408: return "the request did not arrive within the server's --request-timeout";
        case 413: return "request body too large";
        case 503: return "busy";
        default: return "request failed";
    }
}

// Memory estimates of the work a request starts (ServerSettings::request_memory_mb),
// measured as the peak resident size of a fresh server over one request, rounded up:
// indices 3.7 KB per pose at 10 000 poses, 4.9 KB at 100 000; a map 33 bytes per
// node at 1001 nodes; a parsed body up to 14 bytes per byte (an array of poses).
constexpr double kIndicesBytesPerPose = 5000.0;
constexpr double kMapBytesPerNode = 40.0;
constexpr double kParsedBytesPerBodyByte = 16.0;
// After a plan or a request whose work is estimated above kTrimAfterBytes, freed
// memory is handed back to the system (malloc_trim; glibc keeps it otherwise, in the
// arena of the thread that freed it) when the resident size is over
// kTrimAboveResidentBytes. Trimming after every plan made a plan of 300 iterations
// about 20 ms slower (its memory faulted in again); below the threshold it stays.
constexpr std::size_t kTrimAfterBytes = std::size_t{8} << 20;
constexpr std::size_t kTrimAboveResidentBytes = std::size_t{64} << 20;

/// The process's resident size in bytes (/proc/self/statm); 0 when unknown.
std::size_t resident_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long size = 0, resident = 0;
    const int n = std::fscanf(f, "%lu %lu", &size, &resident);
    std::fclose(f);
    return n == 2 ? static_cast<std::size_t>(resident) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

/// malloc_trim when the resident size is over kTrimAboveResidentBytes.
void trim_if_large() {
    if (resident_bytes() > kTrimAboveResidentBytes) malloc_trim(0);
}
// Idle and blocked waits are cut into slices this long, so that stop() ends them.
constexpr int kSliceMs = 50;
// After a stop, an answer already being written gets this long to go out.
constexpr double kStopGraceS = 0.5;

}  // namespace

// Types of Server::Impl's members (a named namespace: they are its fields).
namespace detail {

/// What one worker thread's connection carries from a handler to the loop that reads
/// its requests (httplib runs a connection's requests, handlers included, on one
/// thread): whether to close it after the answer (a body left unread), whether its
/// request ran out of time, and the memory to give back once the answer is sent.
struct Connection {
    bool close = false;
    bool timed_out = false;
    std::size_t reserved_bytes = 0;
};
thread_local Connection* tl_connection = nullptr;

/// Closes the connection after this answer, saying so (the client opens a new one).
void close_after_answer(httplib::Response& res) {
    res.set_header("Connection", "close");
    if (tl_connection) tl_connection->close = true;
}

/// A counting semaphore in bytes: requests reserve the memory their work is estimated
/// to take and wait, until a deadline, while the others hold it. One request larger
/// than the whole budget runs when nothing else does.
class MemoryBudget {
public:
    explicit MemoryBudget(std::size_t capacity) : capacity_(capacity) {}
    bool acquire(std::size_t bytes, const Deadline& until, const std::atomic<bool>& stopping) {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!(used_ == 0 || used_ + bytes <= capacity_)) {
            if (stopping || until.expired()) return false;
            cv_.wait_for(lock, std::chrono::milliseconds(kSliceMs));
        }
        if (stopping) return false;
        used_ += bytes;
        return true;
    }
    void release(std::size_t bytes) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            used_ -= std::min(bytes, used_);
        }
        cv_.notify_all();
    }
    void wake() { cv_.notify_all(); }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    std::size_t capacity_;
    std::size_t used_ = 0;
};

/// A socket read and written under the server's deadlines: each read waits at most the
/// read timeout and never past the request's deadline (set when its first byte is
/// there), each write at most the write timeout and never past the answer's deadline
/// (set at its first write); every wait ends within kSliceMs of stop. cpp-httplib's own
/// stream times out per read only, which a client sending a byte every few seconds
/// never meets.
class DeadlineStream final : public httplib::Stream {
public:
    DeadlineStream(socket_t sock, int read_timeout_ms, int write_timeout_ms, double request_timeout_s,
                   const std::atomic<bool>& stopping, Connection& connection)
        : sock_(sock), read_timeout_ms_(read_timeout_ms), write_timeout_ms_(write_timeout_ms),
          request_timeout_s_(request_timeout_s), stopping_(stopping), connection_(connection) {}

    /// A new request: its deadline starts now, the answer's at its first write.
    void start_request() {
        read_deadline_ = Deadline::after(request_timeout_s_);
        writing_ = false;
    }
    bool buffered() const { return begin_ < end_; }

    bool is_readable() const override { return buffered() || wait(POLLIN, read_timeout_ms_, read_deadline_) > 0; }
    bool is_writable() const override { return wait(POLLOUT, write_timeout_ms_, write_deadline_) > 0; }

    ssize_t read(char* ptr, std::size_t size) override {
        if (!buffered()) {
            if (wait(POLLIN, read_timeout_ms_, read_deadline_) <= 0) return -1;
            const ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, 0);
            if (n <= 0) return n;
            begin_ = 0;
            end_ = static_cast<std::size_t>(n);
        }
        const std::size_t n = std::min(size, end_ - begin_);
        std::memcpy(ptr, buffer_ + begin_, n);
        begin_ += n;
        return static_cast<ssize_t>(n);
    }

    ssize_t write(const char* ptr, std::size_t size) override {
        if (!writing_) {
            writing_ = true;
            write_deadline_ = Deadline::after(request_timeout_s_);
        }
        if (wait(POLLOUT, write_timeout_ms_, write_deadline_) <= 0) return -1;
        return ::send(sock_, ptr, size, MSG_NOSIGNAL);
    }

    void get_remote_ip_and_port(std::string& ip, int& port) const override { address(true, ip, port); }
    void get_local_ip_and_port(std::string& ip, int& port) const override { address(false, ip, port); }
    socket_t socket() const override { return sock_; }

private:
    /// poll() for `events` up to `timeout_ms` and `deadline`, in slices that look at
    /// stopping_; > 0 when ready, 0 on a timeout (the connection's when the deadline passed),
    /// < 0 on an error or a stop.
    int wait(short events, int timeout_ms, const Deadline& deadline) const {
        Deadline timeout = Deadline::after(timeout_ms / 1000.0);
        for (;;) {
            if (stopping_) {
                // A request still being read is dropped; the answers being written (503
                // "shutting down" to a waiting plan) get kStopGraceS in all to go out.
                if (events == POLLIN) return -1;
                if (!stop_grace_) stop_grace_ = Deadline::after(kStopGraceS);
                if (stop_grace_->remaining_s() < timeout.remaining_s()) timeout = *stop_grace_;
            }
            if (deadline.expired()) {
                connection_.timed_out = true;
                return 0;
            }
            const double left_s = std::min(timeout.remaining_s(), deadline.remaining_s());
            if (!(left_s > 0.0)) return 0;
            const int slice = static_cast<int>(std::min<double>(kSliceMs, std::ceil(left_s * 1000.0)));
            pollfd p{sock_, events, 0};
            const int r = ::poll(&p, 1, slice);
            if (r > 0) return (p.revents & (events | POLLHUP | POLLERR)) ? 1 : -1;
            if (r < 0 && errno != EINTR) return -1;
        }
    }

    void address(bool remote, std::string& ip, int& port) const {
        sockaddr_storage a{};
        socklen_t len = sizeof a;
        const int r = remote ? ::getpeername(sock_, reinterpret_cast<sockaddr*>(&a), &len)
                             : ::getsockname(sock_, reinterpret_cast<sockaddr*>(&a), &len);
        ip.clear();
        port = 0;
        if (r != 0) return;
        char text[INET6_ADDRSTRLEN] = "";
        if (a.ss_family == AF_INET) {
            const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
            ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
            port = ntohs(v4->sin_port);
        } else if (a.ss_family == AF_INET6) {
            const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
            ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
            port = ntohs(v6->sin6_port);
        }
        ip = text;
    }

    socket_t sock_;
    int read_timeout_ms_, write_timeout_ms_;
    double request_timeout_s_;
    const std::atomic<bool>& stopping_;
    Connection& connection_;
    Deadline read_deadline_ = Deadline::after(HUGE_VAL), write_deadline_ = Deadline::after(HUGE_VAL);
    bool writing_ = false;
    mutable std::optional<Deadline> stop_grace_;  // set when a write first sees the stop
    char buffer_[4096];
    std::size_t begin_ = 0, end_ = 0;
};

/// cpp-httplib's server with its connection loop replaced: the requests of a connection
/// are read through a DeadlineStream, an idle keep-alive connection and a connection
/// still queued when the server stops are closed at once, and a handler can ask for
/// the connection to be closed after its answer (a body it did not read).
class HttpServer final : public httplib::Server {
public:
    HttpServer(double request_timeout_s, std::atomic<bool>& stopping, MemoryBudget& budget)
        : request_timeout_s_(request_timeout_s), stopping_(stopping), budget_(budget) {}

private:
    bool process_and_close_socket(socket_t sock) override {
        const int read_ms = static_cast<int>(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000);
        const int write_ms = static_cast<int>(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000);
        Connection connection;
        DeadlineStream stream(sock, read_ms, write_ms, request_timeout_s_, stopping_, connection);
        tl_connection = &connection;
        bool ok = false;
        for (std::size_t left = keep_alive_max_count_; left > 0 && !stopping_; --left) {
            if (!stream.buffered() && !wait_for_request(sock)) break;
            stream.start_request();
            bool closed = false;
            ok = process_request(stream, left == 1, closed, nullptr);
            if (connection.reserved_bytes > 0) {  // the answer is sent: its memory is free
                budget_.release(connection.reserved_bytes);
                if (connection.reserved_bytes > kTrimAfterBytes) trim_if_large();
                connection.reserved_bytes = 0;
            }
            if (!ok || closed || connection.close || connection.timed_out) break;
        }
        tl_connection = nullptr;
        ::shutdown(sock, SHUT_RDWR);
        ::close(sock);
        return ok;
    }

    /// Whether a request's first byte arrives within the keep-alive time (and before a stop).
    bool wait_for_request(socket_t sock) const {
        const Deadline idle = Deadline::after(static_cast<double>(keep_alive_timeout_sec_));
        while (!stopping_ && svr_sock_ != INVALID_SOCKET) {
            if (idle.expired()) return false;
            pollfd p{sock, POLLIN, 0};
            const int r = ::poll(&p, 1, kSliceMs);
            if (r > 0) return (p.revents & POLLIN) != 0;
            if (r < 0 && errno != EINTR) return false;
        }
        return false;
    }

    double request_timeout_s_;
    std::atomic<bool>& stopping_;
    MemoryBudget& budget_;
};

}  // namespace detail

using detail::close_after_answer;
using detail::HttpServer;
using detail::MemoryBudget;
using detail::tl_connection;

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// The name in a Host header ("name", "name:port", "[v6]:port"), lower case, without
/// the port, brackets or a final dot.
std::string host_name(const std::string& header) {
    std::string name = header;
    if (!name.empty() && name.front() == '[') {
        const std::size_t close = name.find(']');
        name = close == std::string::npos ? std::string() : name.substr(1, close - 1);
    } else {
        const std::size_t colon = name.find(':');
        if (colon != std::string::npos && name.find(':', colon + 1) == std::string::npos) name.resize(colon);
    }
    if (!name.empty() && name.back() == '.') name.pop_back();
    return lower(name);
}

bool is_address_literal(const std::string& name) {
    unsigned char buffer[sizeof(in6_addr)];
    return ::inet_pton(AF_INET, name.c_str(), buffer) == 1 || ::inet_pton(AF_INET6, name.c_str(), buffer) == 1;
}

bool is_wildcard(const std::string& host) { return host == "0.0.0.0" || host == "::" || host == "[::]"; }

/// "application/json", with or without parameters (charset=utf-8), in any case.
bool is_json_type(const std::string& value) {
    std::string type = lower(value.substr(0, value.find(';')));
    const auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
    type.erase(type.begin(), std::find_if_not(type.begin(), type.end(), blank));
    type.erase(std::find_if_not(type.rbegin(), type.rend(), blank).base(), type.end());
    return type == "application/json";
}

/// Whether a request has a body: a Content-Length other than 0, or a Transfer-Encoding.
bool has_body(const httplib::Request& req) {
    if (req.has_header("Transfer-Encoding")) return true;
    return req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0";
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
    if (host.empty()) {
        throw_invalid("host", "must be an address or a name (0.0.0.0 for every IPv4 interface), got an empty string");
    }
    if (!std::isfinite(request_memory_mb) || !(request_memory_mb >= 1.0) || request_memory_mb > 1e7) {
        throw_invalid("request_memory_mb",
                      "must be a number of megabytes in [1, 1e7], got " + io::format_double(request_memory_mb));
    }
    if (!std::isfinite(request_timeout_s) || !(request_timeout_s >= 0.1) || request_timeout_s > 86400.0) {
        throw_invalid("request_timeout_s",
                      "must be a number of seconds in [0.1, 86400], got " + io::format_double(request_timeout_s));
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

namespace {

/// Thrown by a handler to answer with `status` and the message.
struct Refusal {
    int status;
    std::string message;
};

}  // namespace

struct Server::Impl {
    ServerSettings settings;
    PlanningSettings base;    // what plans start from (base_settings)
    ModeEvaluator evaluator;  // the CLI's defaults (J index, thresholds 0.15 and 75 deg) or the roadmap's
    // Set by stop(): plans are cancelled through it (PlanRequest::cancel), waits end.
    std::shared_ptr<std::atomic<bool>> stopping = std::make_shared<std::atomic<bool>>(false);
    // plan() seeds OMPL's process-wide generator: one at a time.
    std::mutex plan_mutex;
    std::condition_variable plan_done;
    bool planning = false;
    MemoryBudget budget;
    HttpServer http;
    int port = -1;
    int listen_socket = -1;  // the socket being bound (httplib keeps it private)

    explicit Impl(ServerSettings s)
        : settings(std::move(s)),
          base(base_settings(settings)),
          evaluator(base.mechanism, base.index, base.thresholds, base.scene),
          budget(static_cast<std::size_t>(settings.request_memory_mb * 1e6)),
          http(settings.request_timeout_s, *stopping, budget) {
        routes();
    }

    /// Reserves `bytes` of the memory budget for this request until its answer is sent;
    /// 503 when it does not fit within settings.plan_wait_s.
    void reserve(double bytes) {
        const auto n = static_cast<std::size_t>(std::min(bytes, 1e15));
        if (!budget.acquire(n, Deadline::after(settings.plan_wait_s), *stopping)) {
            throw Refusal{503, *stopping ? "shutting down" : "busy: other requests hold the server's memory; try again"};
        }
        if (tl_connection) tl_connection->reserved_bytes += n;
    }

    /// Gives back what this request reserved (its body is parsed): a request never
    /// waits for memory while it holds some, so waiting requests cannot block each other.
    void release_reserved() {
        if (!tl_connection) return;
        budget.release(tl_connection->reserved_bytes);
        tl_connection->reserved_bytes = 0;
    }

    /// The body of a POST, read to at most settings.max_body_bytes (with or without a
    /// Content-Length; a chunked body is never buffered past the limit); 413 past it,
    /// 408 when it does not arrive in time. Its parsing is reserved from the budget
    /// (release_reserved() once parsed).
    std::string read_body(const httplib::ContentReader& content, httplib::Response& res) {
        std::string body;
        bool too_large = false;
        const bool read = content([&](const char* data, std::size_t n) {
            if (n > settings.max_body_bytes - body.size()) {
                too_large = true;
                return false;
            }
            body.append(data, n);
            return true;
        });
        if (!read) {
            close_after_answer(res);  // the rest of the body is unread
            if (too_large || res.status == 413) {
                throw Refusal{413, "request body too large: at most " + std::to_string(settings.max_body_bytes) +
                                       " bytes (the server's --max-body)"};
            }
            if (tl_connection && tl_connection->timed_out) throw Refusal{408, status_message(408)};
            if (*stopping) throw Refusal{503, "shutting down"};
            throw Refusal{400, "request body: could not be read"};
        }
        reserve(kParsedBytesPerBodyByte * static_cast<double>(body.size()));
        return body;
    }

    /// Runs `handler`, mapping the library's errors to statuses.
    template <typename F>
    static void guarded(httplib::Response& res, F&& handler) {
        try {
            handler();
        } catch (const Refusal& r) {
            send_error(res, r.status, r.message);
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

    void indices(const httplib::ContentReader& content, httplib::Response& res) {
        guarded(res, [&] {
            const IndicesRequest r = parse_indices_request(read_body(content, res), settings);
            release_reserved();
            reserve(kIndicesBytesPerPose * static_cast<double>(r.poses.size()));
            std::optional<ModeEvaluator> own;
            nlohmann::json doc = io::indices_document(evaluator_for(r.scene, own), r.poses, r.mode);
            if (r.process_wrench)
                doc["deflection"] = deflection_document(base.mechanism, r.poses, r.mode, *r.process_wrench);
            send_json(res, 200, doc);
        });
    }

    /// POST /api/forward: the poses of readings on the served mechanism (forward.cpp).
    void forward(const httplib::ContentReader& content, httplib::Response& res) {
        guarded(res, [&] {
            ForwardRequest r = parse_forward_request(read_body(content, res), settings);
            release_reserved();
            reserve(kIndicesBytesPerPose * static_cast<double>(r.readings.size()));
            r.options.index = base.index;  // the served index, as /api/indices
            send_json(res, 200, forward_document(settings.mechanism, r));
        });
    }

    /// The served evaluator, or one for a request's own scene (the page's edited scene),
    /// kept in `own`.
    const ModeEvaluator& evaluator_for(const std::shared_ptr<const Scene>& scene,
                                       std::optional<ModeEvaluator>& own) const {
        if (!scene) return evaluator;
        return own.emplace(base.mechanism, base.index, base.thresholds, scene);
    }

    void map(const httplib::Request& req, const httplib::ContentReader* content, httplib::Response& res) {
        guarded(res, [&] {
            const MapRequest r = content ? parse_map_body(read_body(*content, res), settings)
                                         : parse_map_request(req.params, settings);
            release_reserved();
            reserve(kMapBytesPerNode * static_cast<double>(r.grid) * static_cast<double>(r.grid));
            std::optional<ModeEvaluator> own;
            const ModeEvaluator& e = evaluator_for(r.scene, own);
            nlohmann::json doc = io::valid_mode_map_document(e, r.phi, r.grid);
            // With a torque limit and gravity: the payload layer (docs/dynamics.md, "Payload capacity").
            io::add_payload_layer(doc, e, r.scene ? r.scene : base.scene, r.phi, r.grid);
            send_json(res, 200, doc);
        });
    }

    /// POST /api/plan: the body's keys are the request layer's options (the Python
    /// module's names); the layer checks, plans and writes plan.json, and a solved plan
    /// is timed with its samples for the page's player.
    void plan(const httplib::ContentReader& content, httplib::Response& res) {
        guarded(res, [&] {
            const nlohmann::json body = parse_json_object(read_body(content, res), "request body");
            release_reserved();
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
            // Queries on a roadmap may run at once; plans from scratch one at a time.
            const std::optional<requests::PlanOutcome> outcome =
                job.roadmap ? std::optional<requests::PlanOutcome>(requests::run_plan_job(job)) : plan_from_scratch(job);
            if (*stopping) throw Refusal{503, "shutting down"};
            if (!outcome) {
                send_error(res, 503, "busy: another plan is running; try again");
                return;
            }
            nlohmann::json doc = std::move(outcome->document);
            if (job.roadmap && settings.roadmap_repair && !doc.contains("roadmap_repair"))
                doc["roadmap_repair"] = io::roadmap_repair_document(*settings.roadmap_repair, settings.roadmap_file_poses);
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

    /// plan(), one at a time; empty when the running one does not end within
    /// settings.plan_wait_s.
    /// Stopping the server cancels it; a plan waiting for the running one gives up.
    /// Every plan stops at settings.max_plan_time_s, with an iteration budget too.
    std::optional<requests::PlanOutcome> plan_from_scratch(requests::PlanJob job) {
        {
            const Deadline until = Deadline::after(settings.plan_wait_s);
            std::unique_lock<std::mutex> lock(plan_mutex);
            while (planning && !*stopping) {
                if (until.expired()) return std::nullopt;
                plan_done.wait_for(lock, std::chrono::milliseconds(kSliceMs));
            }
            if (*stopping) throw Refusal{503, "shutting down"};
            planning = true;
        }
        struct Done {
            Impl& impl;
            ~Done() {
                // The planner's memory is freed: hand it back to the system.
                trim_if_large();
                {
                    std::lock_guard<std::mutex> lock(impl.plan_mutex);
                    impl.planning = false;
                }
                impl.plan_done.notify_one();
            }
        } done{*this};
        job.request.max_wall_time_s = settings.max_plan_time_s;
        job.request.cancel = stopping;
        return requests::run_plan_job(job);
    }

    /// Ends the waits and cancels the running plan (stop()).
    void begin_stop() {
        *stopping = true;
        plan_done.notify_all();
        budget.wake();
    }

    /// The methods a path takes ("GET, POST"); empty for a path not served.
    static std::string allowed_methods(const std::string& path) {
        static const std::pair<const char*, const char*> api[] = {{"/api/indices", "POST"},
                                                                 {"/api/map", "GET, HEAD, POST"},
                                                                 {"/api/plan", "POST"},
                                                                 {"/api/forward", "POST"},
                                                                 {"/api/geometry", "GET, HEAD"},
                                                                 {"/api/scene", "GET, HEAD"},
                                                                 {"/api/options", "GET, HEAD"}};
        for (const auto& [p, methods] : api) {
            if (path == p) return methods;
        }
        for (std::size_t i = 0; i < kAssetCount; ++i) {
            if (path == kAssets[i].path) return "GET, HEAD";
        }
        return "";
    }

    /// Whether a Host header names this server (ServerSettings::host).
    bool host_allowed(const std::string& header) const {
        const std::string name = host_name(header);
        if (name.empty()) return false;
        if (name == "localhost" || name == "127.0.0.1" || name == "::1") return true;
        if (name == host_name(settings.host.front() == '[' ? settings.host : "[" + settings.host + "]") ||
            name == lower(settings.host))
            return true;
        if (!is_wildcard(settings.host)) return false;
        if (is_address_literal(name)) return true;
        char own[256] = "";
        return ::gethostname(own, sizeof own - 1) == 0 && name == lower(own);
    }

    /// The checks made before a body is read: the Host, the method, a body where none
    /// is taken, its size and its type. An answer here closes the connection when the
    /// request has a body, which is left unread.
    httplib::Server::HandlerResponse screen(const httplib::Request& req, httplib::Response& res) const {
        const auto refuse = [&](int status, const std::string& message) {
            if (has_body(req)) close_after_answer(res);
            send_error(res, status, message);
            return httplib::Server::HandlerResponse::Handled;
        };
        if (!req.has_header("Host")) return refuse(400, "the request has no Host header");
        if (!host_allowed(req.get_header_value("Host"))) {
            return refuse(403, "Host \"" + req.get_header_value("Host") +
                                   "\" is not this server's name; use " + url_host() +
                                   " (or start the server with --host naming the address clients use)");
        }
        const std::string allow = allowed_methods(req.path);
        if (allow.empty()) return refuse(404, status_message(404));
        const bool allowed = req.method == "GET" || req.method == "HEAD" || req.method == "POST"
                                 ? (", " + allow + ",").find(", " + req.method + ",") != std::string::npos
                                 : false;
        if (!allowed) {
            res.set_header("Allow", allow);
            return refuse(405, "method not allowed; use " + allow);
        }
        if (req.method != "POST") {
            if (has_body(req)) return refuse(400, "a " + req.method + " request takes no body");
            return httplib::Server::HandlerResponse::Unhandled;
        }
        if (!is_json_type(req.get_header_value("Content-Type"))) {
            return refuse(415, "Content-Type must be application/json, got \"" + req.get_header_value("Content-Type") +
                                   "\"");
        }
        if (req.has_header("Content-Length")) {
            const std::string length = req.get_header_value("Content-Length");
            const bool digits = !length.empty() && length.size() <= 19 &&
                                length.find_first_not_of("0123456789") == std::string::npos;
            if (!digits) return refuse(400, "Content-Length must be a number of bytes, got \"" + length + "\"");
            if (std::stoull(length) > settings.max_body_bytes) {
                return refuse(413, "request body too large: at most " + std::to_string(settings.max_body_bytes) +
                                       " bytes (the server's --max-body)");
            }
        }
        return httplib::Server::HandlerResponse::Unhandled;
    }

    /// host:port as the URL gives it.
    std::string url_host() const {
        const std::string& host = settings.host;
        const bool v6 = host.find(':') != std::string::npos && host.front() != '[';
        return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
    }

    void routes() {
        using Reader = httplib::ContentReader;
        http.Post("/api/indices",
                  [this](const httplib::Request&, httplib::Response& r, const Reader& c) { indices(c, r); });
        http.Get("/api/map", [this](const httplib::Request& q, httplib::Response& r) { map(q, nullptr, r); });
        http.Post("/api/map", [this](const httplib::Request& q, httplib::Response& r, const Reader& c) { map(q, &c, r); });
        http.Post("/api/plan", [this](const httplib::Request&, httplib::Response& r, const Reader& c) { plan(c, r); });
        http.Post("/api/forward", [this](const httplib::Request&, httplib::Response& r, const Reader& c) { forward(c, r); });
        http.Get("/api/geometry", [this](const httplib::Request&, httplib::Response& r) {
            r.set_content(settings.mechanism.geometry().to_json(), kJson);
        });
        http.Get("/api/scene", [this](const httplib::Request&, httplib::Response& r) {
            r.set_content(settings.scene ? settings.scene->to_json() : Scene{}.to_json(), kJson);
        });
        http.Get("/api/options", [this](const httplib::Request&, httplib::Response& r) {
            send_json(r, 200, options_document(evaluator.thresholds(), evaluator.torque_limit() != nullptr,
                                               settings.roadmap != nullptr));
        });
        for (std::size_t i = 0; i < kAssetCount; ++i) {
            const Asset& a = kAssets[i];
            http.Get(a.path, [&a](const httplib::Request&, httplib::Response& r) {
                r.set_content(reinterpret_cast<const char*>(a.data), a.size, a.content_type);
            });
        }
        // Host, method (405 with Allow), body size and type, before any body is read.
        http.set_pre_routing_handler([this](const httplib::Request& q, httplib::Response& r) { return screen(q, r); });
        // Statuses httplib sets itself (400, 404, 413, ...) get the same JSON body; a
        // request cut by its deadline is 408.
        http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& r) {
            if (tl_connection && tl_connection->timed_out && r.body.empty()) r.status = 408;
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
    // glibc gives each thread that allocates its own arena (up to 8 per core) and keeps
    // what a plan freed in it: 20 plans left 1.3 GB resident. Two arenas, trimmed after
    // each plan, keep the server near its working size (docs/serve.md). Process-wide,
    // before the server's threads start.
    mallopt(M_ARENA_MAX, 2);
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
    if (!impl_) return;
    impl_->begin_stop();
    impl_->http.stop();
}

std::string Server::url() const { return "http://" + impl_->url_host() + "/"; }

}  // namespace vam::server
