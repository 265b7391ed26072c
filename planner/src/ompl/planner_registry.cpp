// The planners plan() can run, and the adapters OMPL's own planners need on the
// mode-switching space.

#include <algorithm>
#include <exception>
#include <array>
#include <functional>
#include <map>
#include <string>
#include <limits>
#include <memory>
#include <vector>

#include <ompl/base/StateSampler.h>
#include <ompl/util/Console.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "planner_internal.hpp"
#include "vam/base/error.hpp"
#include "vam/planner/planner.hpp"
#include "vam/planner/roadmap.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vam::planner {
namespace {

struct PlannerEntry {
    PlannerInfo info;
    std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)> make;  // empty: not an OMPL planner
};

template <class P>
ob::PlannerPtr make(const ob::SpaceInformationPtr& si) {
    return std::make_shared<P>(si);
}

const std::vector<PlannerEntry>& registry() {
    using K = PlannerKind;
    static const std::vector<PlannerEntry> entries{
        {{K::Vamrm, "vamrm", "mode-switching lazy PRM* over (pose, mode), anytime", true},
         make<ModeSwitchingRoadmap>},
        {{K::Lattice, "lattice", "A* on a regular (x, y, phi) x mode lattice (resolution-optimal baseline; slow)", true},
         {}},
        {{K::RRTConnect, "RRTConnect", "OMPL RRT-Connect: fast, not optimising"}, make<og::RRTConnect>},
        {{K::RRTstar, "RRTstar", "OMPL RRT*: asymptotically optimal tree"}, make<og::RRTstar>},
        {{K::InformedRRTstar, "InformedRRTstar", "OMPL Informed RRT*"}, make<og::InformedRRTstar>},
        {{K::PRM, "PRM", "OMPL PRM: multi-query roadmap (multi-threaded: not deterministic)"}, make<og::PRM>},
        {{K::PRMstar, "PRMstar", "OMPL PRM* (multi-threaded: not deterministic)"}, make<og::PRMstar>},
        {{K::LazyPRMstar, "LazyPRMstar", "OMPL Lazy PRM*"}, make<og::LazyPRMstar>},
        {{K::BITstar, "BITstar", "OMPL Batch Informed Trees"}, make<og::BITstar>},
    };
    return entries;
}

const PlannerEntry& entry(PlannerKind kind) {
    for (const auto& e : registry()) {
        if (e.info.kind == kind) return e;
    }
    throw Error(Error::Kind::Internal, "planner", "a planner kind without a registry entry");
}

class ModeGoalStates : public ob::GoalStates {
public:
    using ob::GoalStates::GoalStates;

    double distanceGoal(const ob::State* st) const override {
        const ActuatingMode mode = ModeStateSpace::mode(st);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < getStateCount(); ++i) {
            if (ModeStateSpace::mode(getState(i)) == mode) best = std::min(best, si_->distance(st, getState(i)));
        }
        // Finite (planners subtract distances) but never within the threshold.
        if (best == std::numeric_limits<double>::infinity()) {
            best = si_->distance(st, getState(0)) + si_->getMaximumExtent();
        }
        return best;
    }
};

class SwitchProposingSampler : public ob::StateSampler {
public:
    SwitchProposingSampler(const ob::StateSpace* space, const ModeEvaluator& evaluator, double rate)
        : ob::StateSampler(space), base_(space->allocDefaultStateSampler()), evaluator_(evaluator), rate_(rate) {}

    void sampleUniform(ob::State* state) override {
        if (count_ > 0 && rng_.uniform01() < rate_) {
            const Remembered& r = recent_[static_cast<std::size_t>(rng_.uniformInt(
                0, static_cast<int>(std::min(count_, recent_.size())) - 1))];
            std::array<ActuatingMode, 8> modes;
            int n = 0;
            for (const ActuatingMode& m : all_actuating_modes()) {
                if (r.modes.contains(m)) modes[static_cast<std::size_t>(n++)] = m;
            }
            ModeStateSpace::set(state, r.pose, modes[static_cast<std::size_t>(rng_.uniformInt(0, n - 1))]);
            return;
        }
        base_->sampleUniform(state);
        const Pose pose = ModeStateSpace::pose(state);
        const ModeSet modes = evaluator_.valid_modes(pose);
        if (modes.size() >= 2) recent_[count_++ % recent_.size()] = Remembered{pose, modes};
    }
    void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
        base_->sampleUniformNear(state, near, distance);
    }
    void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
        base_->sampleGaussian(state, mean, stdDev);
    }

private:
    struct Remembered {
        Pose pose;
        ModeSet modes;
    };
    ob::StateSamplerPtr base_;
    ModeEvaluator evaluator_;
    double rate_;
    std::array<Remembered, 256> recent_{};
    std::size_t count_ = 0;
};

}  // namespace

const std::vector<PlannerInfo>& planners() {
    static const std::vector<PlannerInfo> infos = [] {
        std::vector<PlannerInfo> out;
        for (const auto& e : registry()) out.push_back(e.info);
        return out;
    }();
    return infos;
}

const PlannerInfo& planner_info(PlannerKind kind) { return entry(kind).info; }

const std::string& to_string(PlannerKind kind) { return entry(kind).info.name; }

PlannerKind parse_planner(const std::string& name) {
    std::string known;
    for (const auto& e : registry()) {
        if (name == e.info.name) return e.info.kind;
        known += (known.empty() ? "" : ", ") + e.info.name;
    }
    throw_invalid("planner", "unknown planner \"" + name + "\"; known: " + known);
}

const std::vector<std::string>& planner_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const auto& e : registry()) out.emplace_back(e.info.name);
        return out;
    }();
    return names;
}

std::string planner_description(const std::string& name) { return planner_info(parse_planner(name)).description; }

std::vector<PlannerParameter> planner_parameters(PlannerKind kind) {
    if (kind == PlannerKind::Lattice) return detail::lattice_parameters();
    // OMPL's planners declare their parameters when constructed; any space will do.
    const ob::PlannerPtr planner = detail::make_ompl_planner(kind, make_space_information(PlanningSettings{}));
    std::map<std::string, std::string> values;
    planner->params().getParams(values);
    std::vector<PlannerParameter> out;
    for (const auto& [name, value] : values) out.push_back({name, value, planner->params()[name].getRangeSuggestion()});
    return out;
}

void set_log_level(LogLevel level) {
    static const ompl::msg::LogLevel levels[] = {ompl::msg::LOG_DEBUG, ompl::msg::LOG_INFO, ompl::msg::LOG_WARN,
                                                 ompl::msg::LOG_ERROR, ompl::msg::LOG_NONE};
    ompl::msg::setLogLevel(levels[static_cast<int>(level)]);
}

namespace detail {

ob::PlannerPtr make_ompl_planner(PlannerKind kind, const ob::SpaceInformationPtr& si) {
    const PlannerEntry& e = entry(kind);
    return e.make ? e.make(si) : nullptr;
}

void apply_planner_params(ob::Planner& planner, const std::map<std::string, std::string>& params) {
    for (const auto& [name, value] : params) {
        if (!planner.params().hasParam(name)) {
            std::string known;
            for (const auto& p : planner.params().getParams()) known += (known.empty() ? "" : ", ") + p.first;
            throw_invalid("planner_params." + name, "not a parameter of " + planner.getName() + " (its parameters: " + known + ")");
        }
        bool set = false;
        std::string why;
        try {
            set = planner.params().setParam(name, value);
        } catch (const Error& e) {  // the planner's own setter refused the value
            why = ": " + e.reason();
        } catch (const std::exception&) {  // OMPL's conversion of the text
        }
        if (!set) {
            throw_invalid("planner_params." + name, "\"" + value + "\" is not a valid value" +
                                                        (why.empty() ? " (range " + planner.params()[name].getRangeSuggestion() + ")" : why));
        }
    }
}

ob::GoalPtr make_mode_goal(const ob::SpaceInformationPtr& si, const Pose& pose, ModeSet modes) {
    if (modes.empty()) throw_invalid("goal", "no goal mode");
    auto goal = std::make_shared<ModeGoalStates>(si);
    ob::State* s = si->allocState();
    for (const ActuatingMode& m : all_actuating_modes()) {
        if (!modes.contains(m)) continue;
        ModeStateSpace::set(s, pose, m);
        goal->addState(s);  // copies
    }
    si->freeState(s);
    return goal;
}

void use_switch_proposing_sampler(const ob::SpaceInformationPtr& si, const ModeEvaluator& evaluator, double rate) {
    if (!(rate >= 0.0 && rate < 1.0)) throw_invalid("switch_proposal_rate", "must be in [0, 1)");
    si->getStateSpace()->setStateSamplerAllocator([evaluator, rate](const ob::StateSpace* space) {
        return std::make_shared<SwitchProposingSampler>(space, evaluator, rate);
    });
}

ModePath to_mode_path(const og::PathGeometric& path) {
    ModePath out;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
        const Waypoint w{ModeStateSpace::pose(path.getState(i)), ModeStateSpace::mode(path.getState(i))};
        if (!out.waypoints.empty()) {
            const Waypoint& last = out.waypoints.back();
            if (last.mode == w.mode && last.pose.x == w.pose.x && last.pose.y == w.pose.y &&
                last.pose.phi == w.pose.phi) {
                continue;
            }
        }
        out.waypoints.push_back(w);
    }
    return out;
}

}  // namespace detail
}  // namespace vam::planner
