#include "vam/planner/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Time.h>

#include "vamrm_graph.hpp"
#include "vam/base/error.hpp"
#include "vam/base/number_text.hpp"
#include "vam/planner/state_space.hpp"
#include "vam/planner/validity.hpp"

namespace ob = ompl::base;

namespace vam::planner {

struct ModeSwitchingRoadmap::Impl {
    double connection_factor = 1.0;
    double focus_fraction = 0.25;
    double focus_radius = 0.3;
    double search_growth = 0.05;
    double max_edge_length = 0.0;
    int edge_probes = 3;
    double max_memory_mb = kDefaultMemoryBudgetMb;

    std::unique_ptr<detail::VamrmGraph> roadmap;
    ob::OptimizationObjectivePtr objective;
    ob::StateSamplerPtr sampler;
    ob::State* sample = nullptr;
    ompl::RNG rng;
    double rho = 1.0;
    std::function<ModeSet(const Pose&)> valid_modes;
    bool fast_modes = false;  ///< valid_modes is one shared evaluation, not eight checks

    detail::VamrmPath best;
    std::vector<Pose> terminal_poses;
    double time_to_first = -1.0;
    std::size_t samples = 0;
    std::size_t poses_at_last_search = 0;
    bool dirty = false;  ///< the graph changed since the last search
    /// Samples whose cost bound is not below this are rejected; lowered from infinity
    /// only when the memory budget forced a cut below the best cost.
    double sample_bound = std::numeric_limits<double>::infinity();
    double cost_at_last_prune = std::numeric_limits<double>::infinity();
    std::size_t poses_after_last_prune = 0;
    std::size_t prunes = 0;
    std::size_t peak_memory = 0;  ///< the largest memory estimate since the last clear()
    std::size_t bytes_at_last_check = 0;  ///< the estimate at the last pruneDue()
    std::size_t largest_growth = 0;       ///< the largest growth between two pruneDue() calls
};

namespace {

// PRM*'s connection constant e (1 + 1/d) for the three dimensions of a pose.
constexpr double kPrmStarConstant = 2.718281828459045 * (1.0 + 1.0 / 3.0);
// A pruning forced by the memory budget leaves the roadmap at this share of it, so that
// the next one is due only after as many new poses again.
constexpr double kMemoryTarget = 0.6;

void require_range(const std::string& field, double value, double lo, double hi, bool lo_open) {
    require_finite(field, value);
    if (value < lo || (lo_open && value == lo) || value > hi) {
        throw_invalid(field, "must be in " + std::string(lo_open ? "(" : "[") + number_text(lo) + ", " +
                                 number_text(hi) + "], got " + number_text(value));
    }
}

}  // namespace

ModeSwitchingRoadmap::ModeSwitchingRoadmap(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "vamrm"), impl_(std::make_unique<Impl>()) {
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = false;
    specs_.optimizingPaths = true;
    specs_.multithreaded = false;

    using Self = ModeSwitchingRoadmap;
    declareParam<double>("connection_factor", this, &Self::setConnectionFactor, &Self::getConnectionFactor,
                         "0.25:0.25:4.");
    declareParam<double>("focus_fraction", this, &Self::setFocusFraction, &Self::getFocusFraction, "0.:0.05:0.9");
    declareParam<double>("focus_radius", this, &Self::setFocusRadius, &Self::getFocusRadius, "0.05:0.05:2.");
    declareParam<double>("search_growth", this, &Self::setSearchGrowth, &Self::getSearchGrowth, "0.01:0.01:1.");
    declareParam<double>("max_edge_length", this, &Self::setMaxEdgeLength, &Self::getMaxEdgeLength, "0.:0.5:10.");
    declareParam<int>("edge_probes", this, &Self::setEdgeProbes, &Self::getEdgeProbes, "0:1:15");
    declareParam<double>("max_memory_mb", this, &Self::setMaxMemory, &Self::getMaxMemory, "16.:16.:4096.");

    addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(impl_->best.cost); });
    addPlannerProgressProperty("poses INTEGER", [this] { return std::to_string(poseCount()); });
    addPlannerProgressProperty("edges INTEGER", [this] { return std::to_string(edgeCount()); });
    addPlannerProgressProperty("checked edges INTEGER", [this] { return std::to_string(checkedEdgeCount()); });
    addPlannerProgressProperty("searches INTEGER", [this] { return std::to_string(searchCount()); });
}

ModeSwitchingRoadmap::~ModeSwitchingRoadmap() {
    impl_->roadmap.reset();
    if (impl_->sample != nullptr) si_->freeState(impl_->sample);
}

void ModeSwitchingRoadmap::setConnectionFactor(double factor) {
    require_range("vamrm.connection_factor", factor, 0.0, 100.0, true);
    impl_->connection_factor = factor;
}
double ModeSwitchingRoadmap::getConnectionFactor() const { return impl_->connection_factor; }
void ModeSwitchingRoadmap::setFocusFraction(double fraction) {
    require_range("vamrm.focus_fraction", fraction, 0.0, 0.99, false);
    impl_->focus_fraction = fraction;
}
double ModeSwitchingRoadmap::getFocusFraction() const { return impl_->focus_fraction; }
void ModeSwitchingRoadmap::setFocusRadius(double radius) {
    require_range("vamrm.focus_radius", radius, 0.0, 1e6, true);
    impl_->focus_radius = radius;
}
double ModeSwitchingRoadmap::getFocusRadius() const { return impl_->focus_radius; }
void ModeSwitchingRoadmap::setSearchGrowth(double growth) {
    require_range("vamrm.search_growth", growth, 0.0, 100.0, true);
    impl_->search_growth = growth;
}
double ModeSwitchingRoadmap::getSearchGrowth() const { return impl_->search_growth; }
void ModeSwitchingRoadmap::setMaxEdgeLength(double length) {
    require_range("vamrm.max_edge_length", length, 0.0, 1e6, false);
    impl_->max_edge_length = length;
}
double ModeSwitchingRoadmap::getMaxEdgeLength() const { return impl_->max_edge_length; }
void ModeSwitchingRoadmap::setEdgeProbes(int probes) {
    if (probes < 0 || probes > 64) throw_invalid("vamrm.edge_probes", "must be in [0, 64], got " + std::to_string(probes));
    impl_->edge_probes = probes;
}
int ModeSwitchingRoadmap::getEdgeProbes() const { return impl_->edge_probes; }
void ModeSwitchingRoadmap::setMaxMemory(double megabytes) {
    require_range("vamrm.max_memory_mb", megabytes, kMinMemoryBudgetMb, 1e7, false);
    impl_->max_memory_mb = megabytes;
}
double ModeSwitchingRoadmap::getMaxMemory() const { return impl_->max_memory_mb; }
std::size_t ModeSwitchingRoadmap::memoryBytes() const { return impl_->roadmap ? impl_->roadmap->memory_bytes() : 0; }
std::size_t ModeSwitchingRoadmap::peakMemoryBytes() const { return std::max(impl_->peak_memory, memoryBytes()); }
std::size_t ModeSwitchingRoadmap::prunedPoseCount() const {
    return impl_->roadmap ? impl_->roadmap->pruned_poses() : 0;
}
std::size_t ModeSwitchingRoadmap::pruneCount() const { return impl_->prunes; }

double ModeSwitchingRoadmap::timeToFirstSolution() const { return impl_->time_to_first; }
std::size_t ModeSwitchingRoadmap::sampleCount() const { return impl_->samples; }
std::size_t ModeSwitchingRoadmap::poseCount() const { return impl_->roadmap ? impl_->roadmap->pose_count() : 0; }
std::size_t ModeSwitchingRoadmap::vertexCount() const {
    return impl_->roadmap ? boost::num_vertices(impl_->roadmap->graph()) - 2 : 0;
}
std::size_t ModeSwitchingRoadmap::edgeCount() const {
    return impl_->roadmap ? boost::num_edges(impl_->roadmap->graph()) : 0;
}
std::size_t ModeSwitchingRoadmap::checkedEdgeCount() const {
    return impl_->roadmap ? impl_->roadmap->checked_edges() : 0;
}
std::size_t ModeSwitchingRoadmap::searchCount() const { return impl_->roadmap ? impl_->roadmap->searches() : 0; }

void ModeSwitchingRoadmap::setup() {
    Planner::setup();
    auto space = std::dynamic_pointer_cast<ModeStateSpace>(si_->getStateSpace());
    if (!space) throw_invalid("vamrm.space", "the planner needs a ModeStateSpace");
    Impl& I = *impl_;
    I.rho = space->rho();
    if (pdef_) {
        if (!pdef_->hasOptimizationObjective()) {
            pdef_->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
        }
        I.objective = pdef_->getOptimizationObjective();
    } else {
        OMPL_INFORM("%s: problem definition is not specified; setup() must be called again", getName().c_str());
        setup_ = false;
    }
    if (!I.sampler) I.sampler = si_->allocStateSampler();
    if (I.sample == nullptr) I.sample = si_->allocState();

    // With the project's checker the eight modes come from one shared evaluation;
    // any other checker is asked mode by mode.
    if (auto checker = std::dynamic_pointer_cast<const ModeValidityChecker>(si_->getStateValidityChecker())) {
        I.valid_modes = [checker](const Pose& p) { return checker->evaluator().valid_modes(p); };
        I.fast_modes = true;
    } else {
        I.fast_modes = false;
        I.valid_modes = [this](const Pose& p) {
            ModeSet modes;
            for (const ActuatingMode& m : all_actuating_modes()) {
                ModeStateSpace::set(impl_->sample, p, m);
                if (si_->satisfiesBounds(impl_->sample) && si_->isValid(impl_->sample)) modes.insert(m);
            }
            return modes;
        };
    }
}

void ModeSwitchingRoadmap::clear() {
    Planner::clear();
    Impl& I = *impl_;
    I.roadmap.reset();
    I.best = {};
    I.terminal_poses.clear();
    I.time_to_first = -1.0;
    I.samples = 0;
    I.poses_at_last_search = 0;
    I.dirty = false;
    I.sample_bound = std::numeric_limits<double>::infinity();
    I.cost_at_last_prune = std::numeric_limits<double>::infinity();
    I.poses_after_last_prune = 0;
    I.prunes = 0;
    I.peak_memory = 0;
    I.bytes_at_last_check = 0;
    I.largest_growth = 0;
}

void ModeSwitchingRoadmap::clearQuery() {
    // Not Planner::clearQuery(): that calls clear(), which would drop the roadmap.
    pis_.restart();
    Impl& I = *impl_;
    if (I.roadmap) I.roadmap->disconnect_terminals();
    I.best = {};
    I.terminal_poses.clear();
    I.time_to_first = -1.0;
    I.dirty = false;
    I.sample_bound = std::numeric_limits<double>::infinity();
    I.cost_at_last_prune = std::numeric_limits<double>::infinity();
}

std::size_t ModeSwitchingRoadmap::neighbourCount() const {
    const double n = static_cast<double>(impl_->roadmap->pose_count()) + 1.0;
    return static_cast<std::size_t>(std::ceil(impl_->connection_factor * kPrmStarConstant * std::log(n)));
}

std::size_t ModeSwitchingRoadmap::addTerminal(const ob::State* state) {
    Impl& I = *impl_;
    const Pose pose = ModeStateSpace::pose(state);
    std::size_t id = I.roadmap->find_pose(pose);
    if (id == I.roadmap->pose_count()) {
        const ModeSet modes = I.valid_modes(pose);
        if (!modes.contains(ModeStateSpace::mode(state))) return id;  // the checker and the space disagree
        id = I.roadmap->add_pose(pose, modes, neighbourCount(), I.max_edge_length);
    }
    I.terminal_poses.push_back(pose);
    return id;
}

bool ModeSwitchingRoadmap::addTerminals() {
    Impl& I = *impl_;
    while (const ob::State* s = pis_.nextStart()) {
        const std::size_t id = addTerminal(s);
        if (id < I.roadmap->pose_count()) I.roadmap->connect_source(id, ModeStateSpace::mode(s));
    }
    // One attempt per goal sample; GoalStates offers each of its states once.
    while (pis_.haveMoreGoalStates()) {
        const ob::State* g = pis_.nextGoal();
        if (g == nullptr) continue;
        const std::size_t id = addTerminal(g);
        if (id < I.roadmap->pose_count()) I.roadmap->connect_sink(id, ModeStateSpace::mode(g));
    }
    I.dirty = true;
    return I.roadmap->has_source_edges() && I.roadmap->has_sink_edges();
}

bool ModeSwitchingRoadmap::samplePose(Pose& pose) {
    Impl& I = *impl_;
    const bool focus = I.rng.uniform01() < I.focus_fraction;
    if (!focus) {
        I.sampler->sampleUniform(I.sample);
        pose = ModeStateSpace::pose(I.sample);
        return true;
    }
    // Gaussian around a pose of the best path (refines it) or, before there is one,
    // around a start or goal (they often sit in narrow valid regions).
    const auto& graph = I.roadmap->graph();
    const Pose centre = I.best.empty()
                            ? I.terminal_poses[I.rng.uniformInt(0, static_cast<int>(I.terminal_poses.size()) - 1)]
                            : ModeStateSpace::pose(graph[I.best.vertices[I.rng.uniformInt(
                                  0, static_cast<int>(I.best.vertices.size()) - 1)]].state);
    pose.x = centre.x + I.rng.gaussian(0.0, I.focus_radius);
    pose.y = centre.y + I.rng.gaussian(0.0, I.focus_radius);
    pose.phi = std::remainder(centre.phi + I.rng.gaussian(0.0, I.focus_radius / I.rho), 2.0 * kPi);
    ModeStateSpace::set(I.sample, pose, ActuatingMode{});
    return si_->satisfiesBounds(I.sample);
}

void ModeSwitchingRoadmap::search(const ompl::time::point& start) {
    Impl& I = *impl_;
    I.dirty = false;
    I.poses_at_last_search = I.roadmap->pose_count();
    detail::VamrmPath path = I.roadmap->search();
    if (path.empty() || !(path.cost < I.best.cost)) return;
    if (I.best.empty()) I.time_to_first = ompl::time::seconds(ompl::time::now() - start);
    I.best = std::move(path);
    if (const auto& callback = pdef_->getIntermediateSolutionCallback()) {
        std::vector<const ob::State*> states;
        for (detail::Vertex v : I.best.vertices) states.push_back(I.roadmap->graph()[v].state);
        callback(this, states, ob::Cost(I.best.cost));
    }
}

bool ModeSwitchingRoadmap::searchDue() {
    const Impl& I = *impl_;
    if (!I.dirty) return false;
    if (I.best.empty()) return I.roadmap->maybe_connected();
    const double grown = static_cast<double>(I.roadmap->pose_count());
    return grown >= static_cast<double>(I.poses_at_last_search) * (1.0 + I.search_growth);
}

ob::PlannerStatus ModeSwitchingRoadmap::solve(const ob::PlannerTerminationCondition& ptc) {
    checkValidity();
    Impl& I = *impl_;
    const ompl::time::point start = ompl::time::now();
    if (!I.roadmap) {
        I.roadmap = std::make_unique<detail::VamrmGraph>(si_, I.objective, I.rho);
        I.roadmap->set_edge_probes(I.valid_modes, I.fast_modes ? I.edge_probes : 0);
    }
    const ob::Goal* goal = pdef_->getGoal().get();
    if (goal == nullptr || !goal->hasType(ob::GOAL_SAMPLEABLE_REGION)) {
        OMPL_ERROR("%s: the goal must be a sampleable region", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }
    addTerminals();
    if (!I.roadmap->has_source_edges()) return ob::PlannerStatus::INVALID_START;
    if (!I.roadmap->has_sink_edges()) return ob::PlannerStatus::INVALID_GOAL;

    if (searchDue()) search(start);
    // Exactly one evaluation of ptc per sample: an evaluation-counting condition then
    // bounds the work by the number of samples, independently of the clock.
    while (!ptc) {
        ++I.samples;
        Pose pose;
        if (!samplePose(pose)) continue;
        if (!(I.roadmap->cost_bound_through(pose) < std::min(I.best.cost, I.sample_bound))) continue;
        const ModeSet modes = I.valid_modes(pose);
        if (modes.empty()) continue;
        I.roadmap->add_pose(pose, modes, neighbourCount(), I.max_edge_length);
        I.dirty = true;
        if (searchDue()) search(start);
        if (pruneDue()) prune();
    }
    // No extra search when the budget ends: every search happens at a point fixed by the
    // number of poses, so a run with a longer budget passes through every solution a
    // shorter one (same seed) found, and plan() can promise that its cost is no worse.
    // Before the first solution a search runs whenever the roadmap joins start and
    // goal, so nothing is lost there.
    if (I.best.empty()) return ob::PlannerStatus::TIMEOUT;

    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    for (detail::Vertex v : I.best.vertices) path->append(I.roadmap->graph()[v].state);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

bool ModeSwitchingRoadmap::pruneDue() {
    Impl& I = *impl_;
    const detail::VamrmGraph& R = *I.roadmap;
    const std::size_t bytes = R.memory_bytes();
    I.peak_memory = std::max(I.peak_memory, bytes);
    // The budget is a cap on the peak, not a trigger after it: prune while the next
    // growth, judged by the largest seen between two checks, still fits under it.
    if (bytes > I.bytes_at_last_check) I.largest_growth = std::max(I.largest_growth, bytes - I.bytes_at_last_check);
    I.bytes_at_last_check = bytes;
    if (static_cast<double>(bytes + 2 * I.largest_growth) > I.max_memory_mb * 1e6) return true;
    // Informed pruning once the best cost has improved and the roadmap has grown by a
    // quarter since the last pruning (so that its O(n) pass is paid once per n / 4 poses).
    return I.best.cost < I.cost_at_last_prune &&
           static_cast<double>(R.pose_count()) > 1.25 * static_cast<double>(std::max<std::size_t>(I.poses_after_last_prune, 1000));
}

void ModeSwitchingRoadmap::prune() {
    Impl& I = *impl_;
    detail::VamrmGraph& R = *I.roadmap;
    const std::size_t n = R.pose_count();
    std::vector<double> bound(n);
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t id = 0; id < n; ++id) {
        bound[id] = R.cost_bound_through(R.pose(id).pose);
        lowest = std::min(lowest, bound[id]);
    }
    // 1. Informed pruning (as BIT* and informed PRM* do): a pose whose lower bound of the
    //    cost through it is not below the best cost cannot be on a better path.
    double cut = I.best.cost;
    std::vector<bool> keep(n);
    std::size_t kept = 0;
    for (std::size_t id = 0; id < n; ++id) kept += (keep[id] = bound[id] < cut);

    // 2. Over the memory budget: shrink to kMemoryTarget of it, first by lowering the cut
    //    (denser sampling where a better path can be: the cut also bounds new samples),
    //    but never below halfway from the lowest bound to the best cost, then by thinning
    //    the rest at random (with the planner's generator, so a seed still fixes the run).
    const double budget = I.max_memory_mb * 1e6;
    const double per_pose = static_cast<double>(R.memory_bytes()) / static_cast<double>(std::max<std::size_t>(n, 1));
    const auto target = static_cast<std::size_t>(kMemoryTarget * budget / std::max(per_pose, 1.0));
    if (kept > target) {
        std::vector<double> kept_bounds;
        kept_bounds.reserve(kept);
        for (std::size_t id = 0; id < n; ++id) {
            if (keep[id]) kept_bounds.push_back(bound[id]);
        }
        std::nth_element(kept_bounds.begin(), kept_bounds.begin() + static_cast<std::ptrdiff_t>(target),
                         kept_bounds.end());
        double quantile = kept_bounds[target];
        if (!I.best.empty()) {
            quantile = std::max(quantile, lowest + 0.5 * (I.best.cost - lowest));
            I.sample_bound = std::min(I.sample_bound, quantile);
        }
        kept = 0;
        for (std::size_t id = 0; id < n; ++id) kept += (keep[id] = keep[id] && bound[id] < quantile);
        if (kept > target) {
            const double fraction = static_cast<double>(target) / static_cast<double>(kept);
            for (std::size_t id = 0; id < n; ++id) {
                if (keep[id]) keep[id] = I.rng.uniform01() < fraction;
            }
        }
    }
    const auto& graph = R.graph();
    for (detail::Vertex v : I.best.vertices) keep[graph[v].pose] = true;

    const std::vector<detail::Vertex> renumber = R.prune(std::move(keep));
    for (detail::Vertex& v : I.best.vertices) v = renumber[v];
    I.cost_at_last_prune = I.best.cost;
    I.poses_after_last_prune = R.pose_count();
    I.poses_at_last_search = std::min(I.poses_at_last_search, R.pose_count());
    ++I.prunes;
}

void ModeSwitchingRoadmap::getPlannerData(ob::PlannerData& data) const {
    Planner::getPlannerData(data);
    if (!impl_->roadmap) return;
    const detail::VamrmGraph& R = *impl_->roadmap;
    const auto& g = R.graph();
    // Tag: the actuating mode of the vertex.
    for (auto v : boost::make_iterator_range(boost::adjacent_vertices(R.source(), g))) {
        data.addStartVertex(ob::PlannerDataVertex(g[v].state, g[v].mode));
    }
    for (auto v : boost::make_iterator_range(boost::adjacent_vertices(R.sink(), g))) {
        data.addGoalVertex(ob::PlannerDataVertex(g[v].state, g[v].mode));
    }
    for (auto e : boost::make_iterator_range(boost::edges(g))) {
        const auto a = boost::source(e, g), b = boost::target(e, g);
        if (g[a].state == nullptr || g[b].state == nullptr) continue;
        const ob::PlannerDataVertex va(g[a].state, g[a].mode), vb(g[b].state, g[b].mode);
        data.addEdge(va, vb, ob::PlannerDataEdge(), ob::Cost(g[e].weight));
        data.addEdge(vb, va, ob::PlannerDataEdge(), ob::Cost(g[e].weight));
    }
    for (auto v : boost::make_iterator_range(boost::vertices(g))) {
        if (g[v].state != nullptr) data.addVertex(ob::PlannerDataVertex(g[v].state, g[v].mode));
    }
}

}  // namespace vam::planner
