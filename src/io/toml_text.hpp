// TOML text to a toml::table, for every file rockdem reads as TOML (scenarios, their includes, the
// calibration's starting scenario): syntax errors and too deep nesting become InputError with the line.
#pragma once

#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace rockdem {

/// The deepest a TOML file may nest: table header parts, dotted key parts, arrays and inline tables counted
/// together (`[a.b]` then `c.d = [[1]]` is 6 deep). rockdem's scenarios nest at most 5 deep (a wall's
/// triangles). toml++ builds and frees nested tables recursively, so a file nested many thousands deep
/// would overflow the stack: it is refused before it is parsed.
constexpr int kMaxTomlNesting = 100;

/// Throws InputError(file, "", ..., line) at the first place where `text` nests deeper than kMaxTomlNesting.
/// A scan of the text, robust to strings and comments; it does not check the syntax (toml::parse does).
void check_toml_nesting(std::string_view text, const std::string& file);

/// check_toml_nesting, then toml::parse; a syntax error is an InputError with its line.
toml::table parse_toml(const std::string& text, const std::string& file);

}  // namespace rockdem
