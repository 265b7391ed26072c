#include "cli.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include "vam/kinematics/error.hpp"

namespace vam::cli {

void add_model_options(CLI::App& command, CommonOptions& options) {
    command.add_option("--geometry", options.geometry_path, "Geometry file (JSON, docs/conventions.md section 1)");
    command.add_option("--min-inv-kappa", options.min_inv_kappa, "Validity needs kappa_F^-1 above this")
        ->capture_default_str();
    command.add_option("--max-psi", options.max_psi_deg, "Validity needs psi below this (degrees)")
        ->capture_default_str();
}

void add_index_options(CLI::App& command, CommonOptions& options) {
    command.add_option("--index", options.index,
                       "Condition index: J (kinematic Jacobian, the paper's) or A (direct Jacobian)")
        ->capture_default_str();
    command.add_option("--length", options.length,
                       "Normalising length of the index (default: rho for J, 8 for A)");
}

Mechanism load_mechanism(const CommonOptions& options) {
    if (options.geometry_path.empty()) return Mechanism{};
    // read_file rather than Geometry::load: it tells a directory or an endless device
    // from a malformed file (I/O, status 1, rather than invalid input).
    return Mechanism{Geometry::from_json(read_file(options.geometry_path), options.geometry_path)};
}

void add_scene_option(CLI::App& command, CommonOptions& options) {
    command.add_option("--scene", options.scene_path,
                       "Scene file (JSON, docs/conventions.md section 7): obstacles, link and platform widths, clearance");
}

std::shared_ptr<const Scene> load_scene(const CommonOptions& options) {
    if (options.scene_path.empty()) return nullptr;
    return std::make_shared<const Scene>(Scene::from_json(read_file(options.scene_path), options.scene_path));
}

Thresholds load_thresholds(const CommonOptions& options) {
    Thresholds t;
    t.min_inv_kappa = options.min_inv_kappa;
    t.max_psi_deg = options.max_psi_deg;
    try {
        t.validate();
    } catch (const Error& e) {  // name the flag the user typed, not the library field
        throw Error(e.kind(), e.field() == "min_inv_kappa" ? "--min-inv-kappa" : "--max-psi",
                    e.reason() + ", got " + format_double(e.field() == "min_inv_kappa" ? t.min_inv_kappa : t.max_psi_deg));
    }
    return t;
}

IndexOptions load_index_options(const CommonOptions& options) {
    IndexOptions o;
    try {
        o.index = parse_condition_index(options.index);
    } catch (const Error& e) {
        throw Error(e.kind(), "--index", e.reason());
    }
    o.normalizing_length = options.length;
    try {
        o.validate();
    } catch (const Error& e) {
        throw Error(e.kind(), "--length", e.reason() + ", got " + format_double(options.length));
    }
    return o;
}

std::string format_double(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
}

void write_file_atomically(const std::string& path, const std::string& content) {
    if (path.empty()) throw Error(Error::Kind::InvalidInput, "output path", "is empty");
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(status)) throw Error(Error::Kind::Io, path, "cannot be written: is a directory");
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
        // A device or pipe (/dev/stdout, a FIFO) is written in place: renaming over it
        // would replace the device node itself, and a stream has no partial file to leave.
        std::ofstream out(path, std::ios::binary);
        out << content;
        out.flush();
        if (!out) throw Error(Error::Kind::Io, path, "write failed");
        return;
    }
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error(Error::Kind::Io, path, std::string("cannot be written: ") + std::strerror(errno));
        }
        out << content;
        out.flush();
        if (!out) {
            out.close();
            std::remove(tmp.c_str());
            throw Error(Error::Kind::Io, path, "write failed");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw Error(Error::Kind::Io, path, "cannot be written: " + why);
    }
}

std::string read_file(const std::string& path) {
    std::ifstream file;
    std::istream* in = &std::cin;
    const std::string name = path == "-" ? std::string("stdin") : path;
    if (path != "-") {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) throw Error(Error::Kind::Io, path, "cannot be read: is a directory");
        file.open(path, std::ios::binary);
        if (!file) throw Error(Error::Kind::Io, path, std::string("cannot be read: ") + std::strerror(errno));
        in = &file;
    }
    // Read in blocks up to a memory guard, so /dev/zero or a runaway pipe is an error
    // and not an out-of-memory kill.
    std::string text;
    char block[1 << 16];
    while (in->read(block, sizeof block) || in->gcount() > 0) {
        if (text.size() + static_cast<std::size_t>(in->gcount()) > kMaxInputBytes) {
            throw Error(Error::Kind::InvalidInput, name,
                        "is larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB, the input size limit");
        }
        text.append(block, static_cast<std::size_t>(in->gcount()));
    }
    if (in->bad()) throw Error(Error::Kind::Io, name, "read failed");
    return text;
}

}  // namespace vam::cli
