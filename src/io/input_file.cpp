#include "io/input_file.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

std::string byte_size_text(std::uintmax_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    double v = double(bytes);
    int u = 0;
    while (v >= 1024 && u < 4) v /= 1024, ++u;
    return u == 0 ? fmt::format("{} bytes", bytes) : fmt::format("{:g} {}", v, units[u]);
}

namespace {

[[noreturn]] void too_large(const std::string& path, const std::string& what, std::uintmax_t limit) {
    throw InputError(path, "", fmt::format("is larger than the limit of {} for a {} (a device or an endless file?)",
                                           byte_size_text(limit), what));
}

}  // namespace

std::ifstream open_input_file(const std::string& path, const std::string& what, std::uintmax_t limit) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (fs::is_directory(status))
        throw InputError(path, "", std::string("is a folder, not ") + (what.rfind("STL", 0) == 0 ? "an " : "a ") + what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the " + what);
    if (fs::is_regular_file(status)) {
        const std::uintmax_t size = fs::file_size(path, ec);
        if (!ec && size > limit) too_large(path, what, limit);
    }
    return in;
}

std::string read_input_file(const std::string& path, const std::string& what, std::uintmax_t limit) {
    std::ifstream in = open_input_file(path, what, limit);
    std::string data;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk), in.gcount() > 0) {
        if (data.size() + std::uintmax_t(in.gcount()) > limit) too_large(path, what, limit);
        data.append(chunk, std::size_t(in.gcount()));
    }
    if (in.bad()) throw InputError(path, "", "cannot be read (an error reading the " + what + ")");
    return data;
}

}  // namespace rockdem
