// Reading the user's input files (scenarios, includes, CSV specimens, STL meshes) with a bound on their size,
// so that a folder, a device such as /dev/zero or a runaway file is refused with a clear message instead of
// exhausting the memory. The limits are in docs/scenario_format.md ("Limits").
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

namespace rockdem {

/// The most a scenario or include (TOML) file may hold: 64 MiB (large particle sets belong in a CSV file).
inline constexpr std::uintmax_t kMaxTomlFileBytes = std::uintmax_t(64) << 20;
/// The most an STL mesh file may hold: 256 MiB (about 5 million binary triangles).
inline constexpr std::uintmax_t kMaxStlFileBytes = std::uintmax_t(256) << 20;
/// The most a CSV specimen file may hold: 4 GiB, in rows of at most 64 KiB.
inline constexpr std::uintmax_t kMaxCsvFileBytes = std::uintmax_t(4) << 30;
inline constexpr std::size_t kMaxCsvRowBytes = std::size_t(64) << 10;

/// A byte count for messages: "64 MiB", "4 GiB", "1.5 KiB".
std::string byte_size_text(std::uintmax_t bytes);

/// Opens `path` for reading; `what` names the file in messages ("scenario file", "CSV file"). Throws
/// InputError(path, "", reason) if it is a folder, cannot be opened, or is a regular file over `limit` bytes.
std::ifstream open_input_file(const std::string& path, const std::string& what, std::uintmax_t limit);

/// The whole content of `path`, read through open_input_file; also refuses a file that is not regular (a
/// device, a pipe) once it has given more than `limit` bytes.
std::string read_input_file(const std::string& path, const std::string& what, std::uintmax_t limit);

/// Reads a text file (opened by open_input_file) line by line, each line at most `max_line` bytes and `limit`
/// bytes in all, so that a binary file or a device is refused at its first long line.
class LineReader {
public:
    LineReader(const std::string& path, const std::string& what, std::uintmax_t limit, std::size_t max_line);
    /// The next line, less its line end ("\n", "\r\n"); false at the end of the file. Throws InputError(path,
    /// "", ..., line number) for a line over the limit.
    bool next(std::string& line);
    long line_number() const { return line_number_; }

private:
    std::string path_, what_;
    std::uintmax_t limit_, bytes_ = 0;
    std::ifstream in_;
    std::string buffer_;
    long line_number_ = 0;
};

}  // namespace rockdem
