// vam indices: CSV of poses in, CSV of indices per pose and mode out (docs/conventions.md section 6).

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "deflection_columns.hpp"
#include "help_tables.hpp"
#include "table_flags.hpp"
#include "vam/io/csv.hpp"
#include "vam/base/error.hpp"
#include "vam/validity/mode_evaluator.hpp"

namespace vam::cli {
namespace {

int run_indices(const TableFlags& flags) {
    // The options are the table's (requests/src/option_table.cpp), read by the request layer.
    const requests::OptionValues values = flags.values();
    const Mechanism mechanism = values.mechanism("geometry");
    const std::shared_ptr<const Scene> scene = values.scene("scene");
    const ModeEvaluator evaluator(mechanism, read_index_options(values), read_thresholds(values), scene);
    // docs/conventions.md section 7: the feasibility columns appear only with a scene or joint limits,
    // so that every other output stays as it was.
    const bool feasibility_columns = evaluator.feasibility() != nullptr;
    // docs/conventions.md section 11: the static torque ratio, after them, only with a torque limit.
    const bool torque_column = evaluator.torque_limit() != nullptr;
    // docs/elastostatics.md: P's deflection under --process-wrench, last, only when given.
    const std::unique_ptr<ProcessDeflection> deflection =
        ProcessDeflection::from(values, "process_wrench", mechanism, flags.given("geometry") ? flags.text_of("geometry") : "");

    // Two passes over the text: the first validates every row, so a bad row writes
    // nothing; the second evaluates and writes in chunks. Nothing per row is kept, so
    // memory stays at the size of the input however many rows it has.
    const std::string text = read_file(values.text("input"));
    const std::vector<std::string> header{"x", "y", "phi_deg", "mode"};
    struct Row {
        Pose pose;
        double phi_deg = 0.0;
        int mode = 0;
    };
    auto parse_row = [](const io::CsvRow& r) {
        Row row;
        row.pose.x = io::parse_number(r, 0);
        row.pose.y = io::parse_number(r, 1);
        row.phi_deg = io::parse_number(r, 2);
        row.pose.phi = deg_to_rad(row.phi_deg);
        row.mode = io::parse_integer(r, 3);
        if (row.mode < 0 || row.mode > 8) {
            throw_invalid(r.where(3), "mode must be 1 to 8, or 0 for all eight, got " + r.fields[3]);
        }
        return row;
    };
    io::for_each_csv_row(text, header, "input", [&](const io::CsvRow& r) { parse_row(r); });

    // help_tables.cpp: the header and `vam indices --help` come from one list of columns.
    std::string out = indices_header({feasibility_columns, torque_column, deflection != nullptr}) + "\n";
    auto flush = [&out] {
        std::cout.write(out.data(), static_cast<std::streamsize>(out.size()));
        if (!std::cout) throw Error(Error::Kind::Io, "stdout", "write failed");
        out.clear();
    };
    PoseEvaluation e;
    io::for_each_csv_row(text, header, "input", [&](const io::CsvRow& r) {
        const Row row = parse_row(r);
        evaluator.evaluate(row.pose, e);
        if (deflection) deflection->evaluate(row.pose, row.mode);
        const int first = row.mode == 0 ? 1 : row.mode;
        const int last = row.mode == 0 ? 8 : row.mode;
        for (int n = first; n <= last; ++n) {
            const ModeIndices& m = e.modes[n - 1];
            out += format_double(row.pose.x) + ',' + format_double(row.pose.y) + ',' + format_double(row.phi_deg) +
                   ',' + std::to_string(n) + ',' + (e.reachable ? '1' : '0') + ',' + format_double(m.inv_kappa) +
                   ',' + format_double(m.psi_deg()) + ',' + (m.valid ? '1' : '0');
            if (feasibility_columns) {
                out += ',';
                out += e.within_limits ? '1' : '0';
                out += ',';
                out += e.collision_free ? '1' : '0';
            }
            if (torque_column) {  // empty where no static torques exist (unreachable, singular)
                out += ',';
                if (std::isfinite(m.static_torque_ratio)) out += format_double(m.static_torque_ratio);
            }
            if (deflection) deflection->append_csv(out, n);  // empty where C is unbounded
            out += '\n';
        }
        if (out.size() > (1u << 20)) flush();
    });
    flush();
    std::cout.flush();
    if (!std::cout) throw Error(Error::Kind::Io, "stdout", "write failed");
    return 0;
}

}  // namespace

void add_indices_command(CLI::App& app, Job& job) {
    CLI::App* cmd = add_table_command(
        app, "indices", "indices",
        "Kinetostatic indices of poses: CSV x,y,phi_deg,mode on stdin (mode 0 = all eight), CSV out", job, run_indices);
    cmd->footer("\n" + indices_columns_help() + "\n\n" + actuating_modes_help());
}

}  // namespace vam::cli
