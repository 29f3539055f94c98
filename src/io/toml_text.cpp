#include "io/toml_text.hpp"

#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

void check_toml_nesting(std::string_view s, const std::string& file) {
    int line = 1;
    int depth = 0;                 // the current table header's levels, plus every open array and inline table's
    std::vector<char> open;        // the open '[' and '{' of values, innermost last
    std::vector<int> open_levels;  // the levels each of them adds (its own, and those of the key it is the value of)
    bool in_key = true;            // reading a key (up to its '='), else a value
    int key_parts = 1;             // parts of the key being read: a.b.c is 3
    int value_parts = 0;           // parts of the key whose value is being read, until its first bracket
    auto check = [&](int levels) {
        if (levels > kMaxTomlNesting)
            throw InputError(file, "",
                             fmt::format("tables, dotted keys, arrays and inline tables nest more than {} levels deep "
                                         "(the limit; scenarios need at most 6)",
                                         kMaxTomlNesting),
                             line);
    };
    // Past the string that opens at s[i] ('...', "...", '''...''' or """..."""): the index of its last quote.
    auto skip_string = [&](std::size_t i) {
        const char q = s[i];
        const bool multi_line = s.substr(i, 3) == std::string(3, q);
        std::size_t k = i + (multi_line ? 3 : 1);
        for (; k < s.size(); ++k) {
            if (s[k] == '\n') {
                if (!multi_line) return k - 1;  // unterminated: let the parser say so
                ++line;
            } else if (s[k] == '\\' && q == '"') {
                if (k + 1 < s.size() && s[k + 1] == '\n') ++line;
                ++k;
            } else if (s[k] == q && (!multi_line || s.substr(k, 3) == std::string(3, q))) {
                return multi_line ? k + 2 : k;
            }
        }
        return s.size();
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (c == '\n') {
            ++line;
            if (open.empty()) in_key = true, key_parts = 1;
        } else if (c == '#') {
            while (i + 1 < s.size() && s[i + 1] != '\n') ++i;
        } else if (c == '"' || c == '\'') {
            i = skip_string(i);
        } else if (in_key) {
            if (c == '.') {
                check(depth + ++key_parts);
            } else if (c == '=') {
                in_key = false;
                value_parts = key_parts;
                check(depth + value_parts);
            } else if (c == '[' && open.empty()) {  // a table header [a.b] or [[a.b]]
                const bool array_of_tables = i + 1 < s.size() && s[i + 1] == '[';
                int parts = 1;
                for (i += array_of_tables ? 2 : 1; i < s.size() && s[i] != ']' && s[i] != '\n'; ++i) {
                    if (s[i] == '"' || s[i] == '\'') i = skip_string(i);
                    else if (s[i] == '.') check(++parts + (array_of_tables ? 1 : 0));
                }
                if (i < s.size() && s[i] == '\n') --i;  // the newline ends the line above
                depth = parts + (array_of_tables ? 1 : 0);
                check(depth);
            } else if (c == '}' && !open.empty() && open.back() == '{') {  // {} or a trailing comma
                depth -= open_levels.back();
                open.pop_back(), open_levels.pop_back();
                in_key = false;
            }
        } else if (c == '[' || c == '{') {
            open.push_back(c);
            open_levels.push_back(value_parts + 1);
            depth += value_parts + 1;
            value_parts = 0;
            check(depth);
            if (c == '{') in_key = true, key_parts = 1;
        } else if ((c == ']' || c == '}') && !open.empty()) {
            depth -= open_levels.back();
            open.pop_back(), open_levels.pop_back();
        } else if (c == ',' && !open.empty() && open.back() == '{') {
            in_key = true, key_parts = 1;
        }
    }
}

toml::table parse_toml(const std::string& text, const std::string& file) {
    check_toml_nesting(text, file);
    try {
        return toml::parse(text, file);
    } catch (const toml::parse_error& e) {
        throw InputError(file, "", "TOML syntax error: " + std::string(e.description()), int(e.source().begin.line));
    }
}

}  // namespace rockdem
