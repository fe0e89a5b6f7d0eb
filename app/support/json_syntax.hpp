#pragma once
// Where a JSON text first breaks, without exceptions: the JSON file readers
// of app/ parse with exceptions off and ask this for the place to name.
#include <cstddef>
#include <string>

namespace ovicut::app {

// The byte offset (1-based, as nlohmann reports it) of the first syntax
// error in `text`, or 0 if `text` is valid JSON.
std::size_t json_syntax_error_byte(const std::string& text);

// The 1-based line of byte offset `byte` (1-based) in `text`.
std::size_t line_of_byte(const std::string& text, std::size_t byte);

}  // namespace ovicut::app
