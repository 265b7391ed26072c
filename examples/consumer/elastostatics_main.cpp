// The compliance of the stiff table-top example at one pose through the installed library.
#include <cstdio>

#include "vam/elastostatics/compliance.hpp"

int main() {
    vam::Geometry geometry;
    geometry.elastostatics = vam::ElastostaticsParameters{};
    geometry.elastostatics->length_unit_m = 0.05;
    geometry.elastostatics->actuator_stiffness = vam::LegValues{{2000.0, 2000.0, 2000.0}};
    const vam::ElastostaticModel model{vam::Mechanism(geometry)};
    vam::ElastostaticData data;
    const auto& c = vam::compliances(model, data, vam::Pose{5.0, 2.8867513459481287, vam::deg_to_rad(17.5)});
    std::printf("mode 1 compliance C_xx at the centre: %g m/N\n", c[0].matrix(0, 0));
    return c[0].bounded() && c[0].matrix(0, 0) > 0.0 ? 0 : 1;
}
