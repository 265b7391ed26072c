#include "bench_run.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <stdexcept>


#include "vam/planner/planner.hpp"
#include "vam/planner/prepared_roadmap.hpp"
#include "vam/path/verify.hpp"

namespace vam::bench {
namespace {

const char* const kStatusNames[] = {"solved", "no_path", "not_applicable", "error", "crash"};

double resident_mb() {
    std::ifstream statm("/proc/self/statm");
    long size = 0, resident = 0;
    statm >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// Default settings with the query's scene, if it has one.
vam::PlanningSettings query_settings(const Query& q) {
    vam::PlanningSettings settings;
    if (!q.scene_path.empty()) settings.scene = std::make_shared<const Scene>(Scene::load(q.scene_path));
    return settings;
}

void set_message(RunRecord& r, const std::string& text) {
    std::snprintf(r.message, sizeof r.message, "%s", text.c_str());
}

RunRecord run_here(const Query& q, const PlannerConfig& config, std::uint32_t seed, double time_limit_s) {
    RunRecord rec;
    const double base_mb = resident_mb();
    const auto t0 = std::chrono::steady_clock::now();
    try {
        vam::PlanResult r;
        if (config.planner == "roadmap") {
            // A query on the prepared roadmap of the query's scene: join, search,
            // simplify, re-check, as `vam plan --roadmap` does.
            const auto it = config.roadmaps.find(q.scene);
            if (it == config.roadmaps.end() || !it->second) throw std::runtime_error("no roadmap for scene " + q.scene);
            planner::PlanQuery rq;
            rq.start = q.start;
            rq.goal = q.goal;
            rq.seed = seed;
            r = it->second->plan(rq);
        } else {
            planner::PlanRequest req;
            req.start = q.start;
            req.goal = q.goal;
            req.planner = planner::parse_planner(config.planner);
            req.time_limit_s = time_limit_s;
            req.seed = seed;
            req.settings = query_settings(q);
            if (config.single_mode) {
                if (!(q.start_modes & q.goal_modes).contains(*config.single_mode)) {
                    rec.status = RunStatus::NotApplicable;
                    set_message(rec, "the mode is not valid at both ends");
                    return rec;
                }
                // plan() with the modes restricted: the same search, simplification and
                // re-check as every other row, in one mode.
                req.settings.modes = ModeSet(static_cast<std::uint8_t>(1u << (config.single_mode->number() - 1)));
            }
            r = planner::plan(req);
        }
        rec.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rec.status = r.status == vam::PlanStatus::Solved ? RunStatus::Solved : RunStatus::NoPath;
        if (rec.status == RunStatus::Solved) {
            // vam-bench's own re-check of every path a planner emits, at the step of
            // docs/conventions.md section 5.
            const vam::PlanningSettings settings = query_settings(q);
            const ModeEvaluator exact = settings.exact_evaluator();
            const vam::PathCheck check = vam::verify_path(exact, r.path, 0.0, q.start, q.goal);
            rec.verified = check.ok && (!config.single_mode || r.switches == 0);
            if (!check.ok) set_message(rec, "re-check failed: " + check.reason);
            rec.first_s = r.time_to_first_s;
            rec.cost = r.cost;
            rec.length = r.length;
            rec.switches = r.switches;
            rec.clutch_changes = r.clutch_changes;
        }
    } catch (const std::exception& e) {
        rec.status = RunStatus::Error;
        set_message(rec, e.what());
    }
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    rec.memory_mb = std::max(0.0, static_cast<double>(usage.ru_maxrss) / 1024.0 - base_mb);
    return rec;
}

}  // namespace

const char* to_string(RunStatus status) { return kStatusNames[static_cast<int>(status)]; }

RunRecord run_isolated(const Query& query, const PlannerConfig& config, std::uint32_t seed, double time_limit_s) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        close(fds[0]);
        alarm(static_cast<unsigned>(std::ceil(3.0 * time_limit_s)) + 60);  // a hang ends as a crash
        const RunRecord rec = run_here(query, config, seed, time_limit_s);
        const ssize_t n = write(fds[1], &rec, sizeof rec);
        _exit(n == static_cast<ssize_t>(sizeof rec) ? 0 : 1);
    }
    close(fds[1]);
    RunRecord rec;
    std::size_t got = 0;
    auto* bytes = reinterpret_cast<char*>(&rec);
    while (got < sizeof rec) {
        const ssize_t n = read(fds[0], bytes + got, sizeof rec - got);
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
    }
    close(fds[0]);
    int status = 0;
    struct rusage usage {};
    wait4(pid, &status, 0, &usage);
    if (got != sizeof rec || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        rec = RunRecord{};
        rec.status = RunStatus::Crash;
        set_message(rec, WIFSIGNALED(status) ? std::string("killed by signal ") + strsignal(WTERMSIG(status))
                                             : std::string("the run's process failed"));
    }
    return rec;
}

}  // namespace vam::bench
