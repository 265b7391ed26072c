// ModeStateSpace: the path metric of docs/conventions.md section 5 everywhere, modes never invented by
// interpolation, ends bit for bit, sampler uniform in pose and mode.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include <ompl/base/ScopedState.h>

#include "vam/base/error.hpp"
#include "vam/planner/state_space.hpp"

namespace test_state_space {

using namespace vam;
using namespace vam::planner;
namespace ob = ompl::base;

namespace {

// The metric written out independently of vam::pose_distance.
double spec_metric(const Pose& a, const Pose& b, double rho) {
    double d = std::fmod(b.phi - a.phi, 2 * kPi);
    if (d > kPi) d -= 2 * kPi;
    if (d < -kPi) d += 2 * kPi;
    return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + rho * rho * d * d);
}

bool bits_equal(const Pose& a, const Pose& b) { return std::memcmp(&a, &b, sizeof(Pose)) == 0; }

}  // namespace

TEST_CASE("state space distance is the path metric, for the space and its pose subspace") {
    const Mechanism mech;
    auto space = std::make_shared<ModeStateSpace>(mech);
    space->setup();
    const double rho = mech.characteristic_length();
    REQUIRE(space->rho() == Approx(5.0 / std::sqrt(3.0)));
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-3.1, 3.1), x(2.0, 8.0);
    ob::ScopedState<> a(space), b(space);
    for (int i = 0; i < 500; ++i) {
        const Pose pa{x(rng), x(rng), u(rng)}, pb{x(rng), x(rng), u(rng)};
        ModeStateSpace::set(a.get(), pa, ActuatingMode::from_number(1 + i % 8));
        ModeStateSpace::set(b.get(), pb, ActuatingMode::from_number(1 + (i * 3) % 8));
        const double expected = spec_metric(pa, pb, rho);
        REQUIRE(space->distance(a.get(), b.get()) == Approx(expected).epsilon(1e-12));
        const auto* ca = a->as<ob::CompoundState>();
        const auto* cb = b->as<ob::CompoundState>();
        REQUIRE(space->getSubspace(0)->distance(ca->components[0], cb->components[0]) ==
                Approx(expected).epsilon(1e-12));
        REQUIRE(space->distance(a.get(), b.get()) <= space->getMaximumExtent());
    }
    // Across the +-pi cut the short way round counts.
    ModeStateSpace::set(a.get(), Pose{5, 3, kPi - 0.1}, ActuatingMode::from_number(1));
    ModeStateSpace::set(b.get(), Pose{5, 3, -kPi + 0.1}, ActuatingMode::from_number(1));
    REQUIRE(space->distance(a.get(), b.get()) == Approx(rho * 0.2));
}

TEST_CASE("interpolation never invents an intermediate mode and keeps the ends bit for bit") {
    auto space = std::make_shared<ModeStateSpace>(Mechanism());
    space->setup();
    ob::ScopedState<> from(space), to(space), mid(space);
    const Pose pa{4.1, 2.3, 0.31}, pb{5.7, 3.9, -0.42};
    ModeStateSpace::set(from.get(), pa, ActuatingMode::from_number(1));
    ModeStateSpace::set(to.get(), pb, ActuatingMode::from_number(8));
    for (double t : {0.0, 1e-9, 0.25, 0.5, 0.75, 0.999999}) {
        space->interpolate(from.get(), to.get(), t, mid.get());
        REQUIRE(ModeStateSpace::mode(mid.get()).number() == 1);
        const Pose p = ModeStateSpace::pose(mid.get());
        REQUIRE(p.x == Approx(pa.x + t * (pb.x - pa.x)));
    }
    space->interpolate(from.get(), to.get(), 1.0, mid.get());
    REQUIRE(ModeStateSpace::mode(mid.get()).number() == 8);
    REQUIRE(bits_equal(ModeStateSpace::pose(mid.get()), pb));
    space->interpolate(from.get(), to.get(), 0.0, mid.get());
    REQUIRE(bits_equal(ModeStateSpace::pose(mid.get()), pa));
}

TEST_CASE("the default sampler is uniform over the eight modes and stays in the bounds") {
    auto space = std::make_shared<ModeStateSpace>(Mechanism());
    space->setup();
    auto sampler = space->allocStateSampler();
    ob::ScopedState<> s(space);
    std::array<int, 8> count{};
    const int n = 8000;
    for (int i = 0; i < n; ++i) {
        sampler->sampleUniform(s.get());
        REQUIRE(space->satisfiesBounds(s.get()));
        ++count[ModeStateSpace::mode(s.get()).number() - 1];
    }
    for (int c : count) REQUIRE(std::abs(c - n / 8) < 150);  // ~5 sigma
}

TEST_CASE("set() rejects a non-finite pose and wraps phi only when outside -pi to pi") {
    auto space = std::make_shared<ModeStateSpace>(Mechanism());
    ob::ScopedState<> s(space);
    REQUIRE_THROWS_AS(ModeStateSpace::set(s.get(), Pose{NAN, 1, 0}, ActuatingMode()), vam::Error);
    ModeStateSpace::set(s.get(), Pose{5, 3, kPi}, ActuatingMode());
    REQUIRE(ModeStateSpace::pose(s.get()).phi == kPi);
    ModeStateSpace::set(s.get(), Pose{5, 3, 3 * kPi / 2}, ActuatingMode());
    REQUIRE(ModeStateSpace::pose(s.get()).phi == Approx(-kPi / 2));
}

}  // namespace test_state_space
