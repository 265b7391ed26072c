// vam forward: readings of the actuated joints (CSV mode,q1,q2,q3 in degrees) in, the
// poses that give them out: every solution of each row, or with --track the one pose of
// each row continuous with the row before (docs/forward-kinematics.md, "vam forward").
// The flags are the option table's (requests/src/option_table.cpp, command "forward"),
// read through the request layer's OptionValues.

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_output.hpp"
#include "commands.hpp"
#include "vam/io/csv.hpp"
#include "vam/base/error.hpp"
#include "vam/kinematics/forward_kinematics.hpp"
#include "vam/requests/values.hpp"

namespace vam::cli {
namespace {

/// A row that cannot be reached continuously from the one before (--track).
constexpr int kExitNotContinuous = 2;
constexpr const char* kForwardSource = "input";

struct ForwardArgs {
    std::map<std::string, std::string> text;  // key -> the flag's text
    std::map<std::string, bool> flags;
    std::map<std::string, const CLI::Option*> options;
};

/// The header of the CSV text, as io::for_each_csv_row splits it (byte-order mark, CR,
/// spaces and tabs around a name dropped); empty when the text has only blank lines.
std::vector<std::string> header_of(const std::string& text) {
    std::size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(pos, std::min<std::size_t>(end - pos, io::kMaxCsvLineBytes + 1));
        pos = end + 1;
        if (std::all_of(line.begin(), line.end(), blank)) continue;
        std::vector<std::string> fields;
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = line.find(',', start);
            std::string f = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            f.erase(f.begin(), std::find_if_not(f.begin(), f.end(), blank));
            f.erase(std::find_if_not(f.rbegin(), f.rend(), blank).base(), f.end());
            fields.push_back(f);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        return fields;
    }
    return {};
}

/// One parsed row: its reading and its line in the input.
struct InputRow {
    Reading reading;
    int line = 0;
};

/// Every data row of `text` as a reading, the columns mode,q1,q2,q3 located by the
/// header (other columns ignored: a trajectory CSV of `vam plan --trajectory` is valid
/// input). Throws vam::Error(InvalidInput) naming the row (1-based, data rows) and the
/// column, before anything is written.
std::vector<InputRow> read_readings(const std::string& text) {
    const std::vector<std::string> header = header_of(text);
    const std::array<const char*, 4> names{{"mode", "q1", "q2", "q3"}};
    std::array<std::size_t, 4> column{};
    if (!header.empty()) {
        for (std::size_t k = 0; k < names.size(); ++k) {
            const auto it = std::find(header.begin(), header.end(), names[k]);
            if (it == header.end()) {
                throw_invalid(std::string(kForwardSource) + " header, column " + names[k],
                              "is missing: the input needs the columns mode,q1,q2,q3 (in any order, among others)");
            }
            column[k] = static_cast<std::size_t>(it - header.begin());
        }
    }
    std::vector<InputRow> rows;
    const auto visit = [&](const io::CsvRow& r) {
        const std::string where = std::string(kForwardSource) + " row " + std::to_string(rows.size() + 1) + " (line " +
                                  std::to_string(r.line) + "), column ";
        std::size_t at = 0;  // which of the four columns is being read
        try {
            const int mode = io::parse_integer(r, column[0]);
            std::array<double, 3> q{};
            for (at = 1; at < 4; ++at) q[at - 1] = deg_to_rad(io::parse_number(r, column[at]));
            at = 0;
            rows.push_back({Reading::from(mode, q), r.line});
        } catch (const Error& e) {
            // Reading::from names "mode" or "q1".."q3"; the CSV reader "input line N, column q2".
            const bool q = e.field() == "q1" || e.field() == "q2" || e.field() == "q3";
            throw Error(e.kind(), where + (q ? e.field() : std::string(names[at])), e.reason());
        }
    };
    try {
        // An input with no header is the reader's "input: is empty: expected the header ...".
        io::for_each_csv_row(text, header.empty() ? std::vector<std::string>{"mode", "q1", "q2", "q3"} : header,
                             kForwardSource, visit);
    } catch (const Error& e) {
        // A row with fewer fields than the header ("input line 7: expected 4 fields, got
        // 3") is a missing value: named by its row and the first column it lacks.
        const std::string line_prefix = std::string(kForwardSource) + " line ";
        const std::size_t got = e.reason().rfind("got ");
        if (e.field().compare(0, line_prefix.size(), line_prefix) != 0 || e.reason().compare(0, 9, "expected ") != 0 ||
            got == std::string::npos)
            throw;
        const std::size_t fields = std::strtoul(e.reason().c_str() + got + 4, nullptr, 10);
        const std::string where = std::string(kForwardSource) + " row " + std::to_string(rows.size() + 1) + " (" +
                                  e.field().substr(std::strlen(kForwardSource) + 1) + ")";
        for (std::size_t k = 0; k < names.size(); ++k) {
            if (column[k] >= fields) {
                throw Error(e.kind(), where + ", column " + names[k],
                            "is missing: the row has " + std::to_string(fields) + " fields, the header " +
                                std::to_string(header.size()));
            }
        }
        throw Error(e.kind(), where, e.reason());
    }
    return rows;
}

void write_forward_out(std::string& out) {
    std::cout.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!std::cout) throw Error(Error::Kind::Io, "stdout", "write failed");
    out.clear();
}

void append_solution(std::string& out, std::size_t row, const ForwardSolution& s, bool near_singular) {
    out += std::to_string(row) + ',' + format_double(s.pose.x) + ',' + format_double(s.pose.y) + ',' +
           format_double(rad_to_deg(s.pose.phi)) + ',' + s.working_mode.str() + ',' + format_double(s.inv_kappa) +
           ',' + format_double(s.psi_deg) + ',' + (near_singular ? '1' : '0') + '\n';
}

int run_forward(const ForwardArgs& a) {
    requests::OptionValues values("forward", requests::Spelling::Cli, true, true);
    for (const auto& [key, option] : a.options) {
        if (option->count() == 0) continue;
        if (a.flags.count(key)) values.set(key, a.flags.at(key));
        else values.set(key, a.text.at(key));
    }
    const Mechanism mechanism = values.mechanism("geometry");
    const std::string wm_text = values.text("working_mode");
    const bool track = values.flag("track");
    const std::optional<Pose> start = values.pose("start");
    if (track && !start) throw_invalid("--track", "needs --start X,Y,PHI, the pose of the first row");
    if (start && !track) throw_invalid("--start", "is the start of --track; give --track too");

    ForwardOptions forward;
    if (!wm_text.empty()) forward.working_mode = WorkingMode::parse(wm_text);
    const std::vector<InputRow> rows = read_readings(read_file(values.text("input")));

    std::string out = "row,x,y,phi_deg,working_mode,inv_kappa,psi_deg,near_singular\n";
    if (!track) {
        for (std::size_t k = 0; k < rows.size(); ++k) {
            const ForwardResult r = forward_kinematics(mechanism, rows[k].reading, forward);
            for (const ForwardSolution& s : r.solutions) append_solution(out, k + 1, s, r.near_singularity);
            if (out.size() > (1u << 20)) write_forward_out(out);
        }
        write_forward_out(out);
        return 0;
    }

    if (rows.empty()) throw_invalid(kForwardSource, "has no rows: --track needs the first row of --start");
    std::vector<Reading> readings;
    readings.reserve(rows.size());
    for (const InputRow& r : rows) readings.push_back(r.reading);
    TrackingOptions tracking;
    tracking.forward = forward;
    TrackingResult t;
    try {
        t = track_forward(mechanism, *start, readings, tracking);
    } catch (const Error& e) {
        if (e.field() != "start") throw;
        throw Error(e.kind(), "--start", e.reason() + " (row 1, line " + std::to_string(rows[0].line) + ")");
    }
    std::string failure;
    if (t.status != TrackStatus::Ok) {
        failure = "row " + std::to_string(t.failed_row + 1) + " (line " + std::to_string(rows[t.failed_row].line) +
                  "): " + t.message.substr(t.message.find(": ") + 2);  // the library's "row N: why"
    }
    for (std::size_t k = 0; k < t.poses.size(); ++k) {
        const TrackedPose& p = t.poses[k];
        if (forward.working_mode && !(p.working_mode == *forward.working_mode)) {
            failure = "row " + std::to_string(k + 1) + " (line " + std::to_string(rows[k].line) +
                      "): the tracked pose leaves the working mode " + wm_text + " for " + p.working_mode.str();
            break;
        }
        const std::optional<ForwardSolution> s = forward_solution(mechanism, readings[k], p.pose, p.working_mode, forward.index);
        if (!s) throw Error(Error::Kind::Internal, "row " + std::to_string(k + 1), "the tracked pose is unreachable");
        ForwardSolution solution = *s;
        solution.pose = p.pose;  // phi continuous along the rows
        append_solution(out, k + 1, solution, s->parallel_singularity < forward.singularity_threshold);
        if (out.size() > (1u << 20)) write_forward_out(out);
    }
    write_forward_out(out);
    if (!failure.empty()) {
        std::cerr << "vam: not continuous: " << failure << "\n";
        return kExitNotContinuous;
    }
    return 0;
}

/// What --help shows for an option's value.
std::string forward_value_name(const requests::OptionSpec& spec) {
    switch (spec.type) {
        case requests::OptionType::Pose: return "X,Y,PHI";
        case requests::OptionType::Choice: return "SIGNS";
        default: return "FILE";
    }
}

}  // namespace

void add_forward_command(CLI::App& app, Job& job) {
    auto a = std::make_shared<ForwardArgs>();
    CLI::App* cmd = app.add_subcommand(
        "forward", "Forward kinematics: CSV of readings mode,q1,q2,q3 (degrees) on stdin, CSV of the poses that give "
                   "them out (row,x,y,phi_deg,working_mode,inv_kappa,psi_deg,near_singular); --track --start: one "
                   "continuous pose per row");
    for (const requests::OptionSpec* spec : requests::options_of("forward", requests::kCli)) {
        CLI::Option* option = nullptr;
        if (spec->type == requests::OptionType::Flag) {
            option = cmd->add_flag(spec->flag, a->flags[spec->key], spec->help);
        } else {
            option = cmd->add_option(spec->flag, a->text[spec->key], spec->help)->type_name(forward_value_name(*spec));
            if (!spec->default_text.empty()) option->default_str(spec->default_text);
        }
        a->options[spec->key] = option;
    }
    cmd->callback([a, &job] { job = [a] { return run_forward(*a); }; });
}

}  // namespace vam::cli
