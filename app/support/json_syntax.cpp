#include "app/support/json_syntax.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace ovicut::app {
namespace {

using json = nlohmann::json;

// A SAX handler that accepts everything and keeps the place of a syntax error.
struct ErrorPlace : nlohmann::json_sax<json> {
  std::size_t byte = 0;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t pos, const std::string&, const nlohmann::detail::exception&) override {
    byte = std::max<std::size_t>(pos, 1);
    return false;
  }
};

}  // namespace

std::size_t json_syntax_error_byte(const std::string& text) {
  ErrorPlace place;
  (void)json::sax_parse(text, &place, json::input_format_t::json, /*strict=*/true);
  return place.byte;
}

std::size_t line_of_byte(const std::string& text, std::size_t byte) {
  const std::size_t upto = std::min(byte == 0 ? 0 : byte - 1, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
}

}  // namespace ovicut::app
