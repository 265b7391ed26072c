// `vam plan`'s words about a timed plan in its summary line.

#include "plan_notes.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace vam::cli {

std::string timing_summary(const vam::Trajectory* trajectory, const vam::TimeSchedule* by_time) {
    std::string text;
    char buffer[160];
    if (trajectory) {
        const vam::Trajectory& t = *trajectory;
        std::snprintf(buffer, sizeof buffer, "; motion %.3g s", t.duration);
        text += buffer;
        std::vector<std::string> parts;
        if (!t.switches.empty()) {
            std::snprintf(buffer, sizeof buffer, "%zu switch hold%s", t.switches.size(), t.switches.size() == 1 ? "" : "s");
            parts.emplace_back(buffer);
        }
        if (!t.stops.empty()) {
            std::snprintf(buffer, sizeof buffer, "%zu stop%s", t.stops.size(), t.stops.size() == 1 ? "" : "s");
            parts.emplace_back(buffer);
        }
        if (!parts.empty()) text += " (" + parts[0] + (parts.size() > 1 ? ", " + parts[1] : "") + ")";
        if (t.has_torques()) {
            // Torques in N m with a dynamics object; the static J^T w of a payload otherwise.
            const char* unit = t.dynamic_torques ? " N m" : "";
            std::snprintf(buffer, sizeof buffer, "; peak torque %.3g, %.3g, %.3g%s", t.peak_torque[0], t.peak_torque[1],
                          t.peak_torque[2], t.max_torque ? "" : unit);
            text += buffer;
            if (t.max_torque) {
                const auto& limit = *t.max_torque;
                double margin = 1.0;  // the smallest share of a limit left unused
                for (int i = 0; i < 3; ++i)
                    if (limit[i] > 0.0) margin = std::min(margin, 1.0 - t.peak_torque[i] / limit[i]);
                if (limit[0] == limit[1] && limit[1] == limit[2])
                    std::snprintf(buffer, sizeof buffer, " of %.3g%s", limit[0], unit);
                else
                    std::snprintf(buffer, sizeof buffer, " of %.3g, %.3g, %.3g%s", limit[0], limit[1], limit[2], unit);
                text += buffer;
                std::snprintf(buffer, sizeof buffer, ", margin %.2g %%%s", 100.0 * margin,
                              margin < 0.05 ? ": the torque limit binds" : "");
                text += buffer;
            }
        }
    }
    if (by_time) {
        const double gain = by_time->given_duration > 0.0 ? 1.0 - by_time->duration / by_time->given_duration : 0.0;
        std::snprintf(buffer, sizeof buffer, "; --schedule time: %.3g s against %.3g s (%.2g %% faster)", by_time->duration,
                      by_time->given_duration, 100.0 * gain);
        text += buffer;
    }
    return text;
}

}  // namespace vam::cli
