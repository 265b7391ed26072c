#include "vam/base/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "vam/base/error.hpp"

namespace vam {

std::string read_input_file(const std::string& path, std::size_t max_bytes) {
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
    // Read in blocks up to the limit, so /dev/zero or a runaway pipe is an error and
    // not an out-of-memory kill.
    std::string text;
    char block[1 << 16];
    while (in->read(block, sizeof block) || in->gcount() > 0) {
        if (text.size() + static_cast<std::size_t>(in->gcount()) > max_bytes) {
            const std::string limit = max_bytes >= (std::size_t{1} << 20) ? std::to_string(max_bytes >> 20) + " MiB"
                                                                          : std::to_string(max_bytes) + " bytes";
            throw Error(Error::Kind::InvalidInput, name, "is larger than " + limit + ", the input size limit");
        }
        text.append(block, static_cast<std::size_t>(in->gcount()));
    }
    if (in->bad()) throw Error(Error::Kind::Io, name, "read failed");
    return text;
}

}  // namespace vam
