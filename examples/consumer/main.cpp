// Evaluates the paper's mechanism at its centre through the installed library.
#include <cstdio>

#include "vam/validity/mode_evaluator.hpp"

int main() {
    const vam::Mechanism mechanism;
    const vam::ModeEvaluator evaluator(mechanism);
    vam::PoseEvaluation e;
    evaluator.evaluate(vam::Pose{5.0, 2.8867513459481287, vam::deg_to_rad(17.5)}, e);
    std::printf("valid modes at the centre: %s\n", e.valid.str().c_str());
    return e.valid.empty() ? 1 : 0;
}
