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

/// "a CSV file", "an STL file".
std::string a(const std::string& what) { return (what.rfind("STL", 0) == 0 ? "an " : "a ") + what; }

[[noreturn]] void too_large(const std::string& path, const std::string& what, std::uintmax_t limit) {
    throw InputError(path, "", fmt::format("is larger than the limit of {} for {} (a device or an endless file?)",
                                           byte_size_text(limit), a(what)));
}

}  // namespace

std::ifstream open_input_file(const std::string& path, const std::string& what, std::uintmax_t limit) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (fs::is_directory(status))
        throw InputError(path, "", "is a folder, not " + a(what));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the " + what);
    if (fs::is_regular_file(status)) {
        const std::uintmax_t size = fs::file_size(path, ec);
        if (!ec && size > limit) too_large(path, what, limit);
    }
    return in;
}

LineReader::LineReader(const std::string& path, const std::string& what, std::uintmax_t limit, std::size_t max_line)
    : path_(path), what_(what), limit_(limit), in_(open_input_file(path, what, limit)), buffer_(max_line + 1, '\0') {}

bool LineReader::next(std::string& line) {
    in_.getline(buffer_.data(), std::streamsize(buffer_.size()));
    const std::size_t got = std::size_t(in_.gcount());  // with the '\n' taken, unless at the end of the file
    if (got == 0 && in_.eof()) {
        if (in_.bad()) throw InputError(path_, "", "cannot be read (an error reading the " + what_ + ")");
        return false;
    }
    ++line_number_;
    if (in_.fail())
        throw InputError(path_, "", fmt::format("line {} is longer than {} (not {}?)", line_number_,
                                                byte_size_text(buffer_.size() - 1), a(what_)), int(line_number_));
    if ((bytes_ += got) > limit_) too_large(path_, what_, limit_);
    line.assign(buffer_.data(), in_.eof() ? got : got - 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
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
