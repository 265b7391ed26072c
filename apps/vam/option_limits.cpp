#include "option_limits.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "vam/base/error.hpp"
#include "vam/requests/values.hpp"

namespace vam::cli {
using requests::bound_text;

void apply_option_limits(CLI::App& command) {
    for (const requests::OptionSpec& spec : requests::option_table()) {
        const bool numeric = spec.type == requests::OptionType::Real || spec.type == requests::OptionType::Integer;
        if (!numeric || !spec.in(command.get_name()) || !spec.taken_by(requests::kCli)) continue;
        CLI::Option* option = command.get_option_no_throw(spec.flag);
        if (option == nullptr) continue;
        const requests::OptionSpec* s = &spec;
        option->transform(CLI::Validator(
            [s](std::string& text) -> std::string {
                try {
                    const std::string typed = text;
                    if (s->type == requests::OptionType::Integer &&
                        (typed.empty() || typed.find_first_not_of("0123456789+-") != std::string::npos))
                        return "\"" + typed + "\" is not a whole number in decimal digits";
                    const double v = requests::decimal_number(typed, s->flag);
                    // The command's own check names a negative value; CLI11 reads the
                    // digits without C's octal ("010" is ten).
                    if (s->type == requests::OptionType::Integer && v >= 0 && v <= 1.8e19) text = bound_text(v);
                    requests::check_bounds(*s, v, typed, s->flag);
                    return "";
                } catch (const Error& e) {
                    return e.reason();
                }
            },
            "", "bound"));
    }
}

void check_workspace_work(int grid, std::size_t orientations) {
    const double poses = static_cast<double>(grid) * grid * static_cast<double>(orientations);
    if (poses > kMaxWorkspacePoses) {
        throw_invalid("--grid and --phi-step",
                      "--grid " + std::to_string(grid) + " gives " + bound_text(static_cast<double>(grid) * grid) +
                          " positions, times " + std::to_string(orientations) + " orientations = " + bound_text(poses) +
                          " poses, above the bound " + bound_text(kMaxWorkspacePoses) +
                          " (about 10 minutes on two cores); coarsen the grid or the orientation step");
    }
}

}  // namespace vam::cli
