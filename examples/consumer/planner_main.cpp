// Builds the planning space through the installed planner library.
#include <cstdio>

#include "vam/planner/state_space.hpp"

int main() {
    const vam::Mechanism mechanism;
    auto space = std::make_shared<vam::planner::ModeStateSpace>(mechanism);
    std::printf("planning space dimension: %u\n", space->getDimension());
    return space->getDimension() == 4 ? 0 : 1;
}
