// Errors rockdem reports. InputError: the user's input is wrong (exit code 2). RunError: a run failed,
// e.g. it went unstable (exit code 1). The library never exits; apps/rockdem maps these to exit codes.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace rockdem {

class InputError : public std::runtime_error {
public:
    /// file: the scenario file (may be empty); key: the dotted key path (may be empty); reason: what is wrong
    /// and what is allowed.
    InputError(std::string file, std::string key, const std::string& reason, int line = 0)
        : std::runtime_error(compose(file, key, reason, line)), file_(std::move(file)), key_(std::move(key)),
          reason_(reason), line_(line) {}
    const std::string& file() const { return file_; }
    const std::string& key() const { return key_; }
    int line() const { return line_; }
    const std::string& reason() const { return reason_; }

private:
    static std::string compose(const std::string& file, const std::string& key, const std::string& reason,
                               int line) {
        std::ostringstream s;
        if (!file.empty()) {
            s << file;
            if (line > 0) s << ':' << line;
            s << ": ";
        }
        if (!key.empty()) s << key << ": ";
        s << reason;
        return s.str();
    }
    std::string file_, key_, reason_;
    int line_ = 0;
};

class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace rockdem
