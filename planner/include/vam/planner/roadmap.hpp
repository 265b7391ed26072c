#pragma once
// The mode-switching roadmap ("vamrm"): a lazy, anytime PRM* over (pose, actuating
// mode) built for the VAM's planning problem (docs/conventions.md section 5).
//
// Each sampled pose becomes one vertex per actuating mode valid there; the modes of a
// pose are joined by switch edges (cost: the objective's switch cost), and vertices of
// the same mode at nearby poses by motion edges. Motion edges are checked only when a
// shortest-path search wants to use them (LazyPRM), so a pose costs one all-modes
// evaluation plus a nearest-neighbour query, and the validity of a motion is paid for
// only on the few edges that can be part of a best path.

#include <cstddef>
#include <memory>

#include <ompl/base/Planner.h>
#include <ompl/util/Time.h>

#include "vam/kinematics/pose.hpp"
#include "vam/path/settings.hpp"

namespace vam::planner {

/// An OMPL planner for ModeStateSpace (state_space.hpp). Start and goal states are
/// taken from the problem definition: several start states (or a GoalStates goal)
/// whose poses coincide offer the planner a free choice among their modes, which is
/// how a free start or goal mode is expressed. Edge costs come from the problem's
/// optimisation objective; the objective's motionCostHeuristic() must be a lower
/// bound of motionCost() (OMPL's contract), and costs must add along a path.
///
/// Termination: the planner evaluates the termination condition exactly once per
/// roadmap sample, so a condition that counts its evaluations bounds the work by the
/// number of samples and makes the result a function of the seed alone.
class ModeSwitchingRoadmap : public ompl::base::Planner {
public:
    explicit ModeSwitchingRoadmap(const ompl::base::SpaceInformationPtr& si);
    ~ModeSwitchingRoadmap() override;

    void setup() override;
    using ompl::base::Planner::solve;  // solve(seconds) and the other conveniences
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
    /// Forgets the roadmap, the query and the best path.
    void clear() override;
    /// Forgets the query but keeps the roadmap for the next one (multi-query use).
    void clearQuery() override;
    void getPlannerData(ompl::base::PlannerData& data) const override;

    /// Multiplier of PRM*'s neighbour count k = factor * e (1 + 1/d) log n, d = 3.
    /// Must be positive (1 is the asymptotically optimal choice).
    void setConnectionFactor(double factor);
    double getConnectionFactor() const;
    /// Fraction of the samples drawn around the start and goal (before the first
    /// solution) or around the best path (after it), in [0, 1).
    void setFocusFraction(double fraction);
    double getFocusFraction() const;
    /// Standard deviation of focused samples, in the path metric; positive.
    void setFocusRadius(double radius);
    double getFocusRadius() const;
    /// Once a path is known, search again when the number of poses has grown by this
    /// fraction since the last search; positive.
    void setSearchGrowth(double growth);
    double getSearchGrowth() const;
    /// Motion edges longer than this (path metric) are not added; 0 means no limit.
    void setMaxEdgeLength(double length);
    double getMaxEdgeLength() const;

    /// Interior points of a new motion edge at which its mode must be valid before it
    /// is added (all modes of a neighbour evaluated at once); 0 adds every edge. In
    /// [0, 64]. Only with the project's ModeValidityChecker (others: ignored).
    void setEdgeProbes(int probes);
    int getEdgeProbes() const;

    /// Budget of the roadmap's memory (its own estimate, memoryBytes()), in megabytes;
    /// >= kMinMemoryBudgetMb. Whenever the roadmap would exceed it, poses that cannot
    /// improve the best path are forgotten first (informed pruning), then the least
    /// promising ones, until it holds 60 % of the budget; the planner keeps sampling
    /// and improving within it. Informed pruning also runs without memory pressure
    /// each time the best cost has improved and the roadmap has grown by a quarter.
    void setMaxMemory(double megabytes);
    double getMaxMemory() const;
    /// The roadmap's memory estimate in bytes; poses forgotten by pruning, and prunings.
    std::size_t memoryBytes() const;
    std::size_t peakMemoryBytes() const;  ///< the largest memoryBytes() since the last clear()
    std::size_t prunedPoseCount() const;
    std::size_t pruneCount() const;

    /// Seconds from the start of solve() to the first solution; negative when none.
    double timeToFirstSolution() const;
    /// Samples drawn (valid or not), poses kept, graph vertices and edges, and motion
    /// edges checked, since the last clear().
    std::size_t sampleCount() const;
    std::size_t poseCount() const;
    std::size_t vertexCount() const;
    std::size_t edgeCount() const;
    std::size_t checkedEdgeCount() const;
    /// Shortest-path searches run (each round of the lazy check counts).
    std::size_t searchCount() const;

private:
    std::size_t neighbourCount() const;
    std::size_t addTerminal(const ompl::base::State* state);
    bool addTerminals();
    bool samplePose(Pose& pose);
    bool searchDue();
    bool pruneDue();
    void prune();
    void search(const ompl::time::point& start);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vam::planner
