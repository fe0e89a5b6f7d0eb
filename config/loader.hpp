#pragma once
// Loading the cell configuration (start-up only: this code throws).
//
// Every key is required, typed and range-checked; unknown keys are refused.
// A refusal is a ConfigError whose what() is the one line the command line
// prints: `FILE:LINE: KEY: what is wrong (expected ...)`, or `FILE:LINE: what`
// for a TOML syntax error (duplicate keys included).
#include <stdexcept>
#include <string>
#include <string_view>

#include "config/cell_config.hpp"

namespace ovicut::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads and validates a configuration file. Throws ConfigError.
CellConfig load_file(const std::string& path);

// Validates configuration text; `source` names it in messages. Throws ConfigError.
CellConfig load_string(std::string_view text, const std::string& source);

// The shipped config/cell.sim.toml, built into the program.
std::string_view embedded_sim_toml();
inline constexpr const char* kEmbeddedSimName = "config/cell.sim.toml (built in)";
CellConfig load_embedded_sim();

// The HMI's bearer token from [hmi] token_file (start-up only): one line of
// at least 16 printable characters; a file that group or others may read is
// refused ("PATH: hmi.token_file: what"). Throws ConfigError.
std::string read_hmi_token(const std::string& path);
// A --hmi HOST:PORT given on the command line instead of [hmi] listen: the
// same rules as the file (a non-loopback address needs token_file). Throws
// ConfigError naming `what` (e.g. "--hmi").
void check_hmi_listen(const HmiConfig& h, const std::string& what);

}  // namespace ovicut::config
