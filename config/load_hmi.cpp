// [hmi]: the operator's web page (docs/hmi.md). Both keys optional; an HMI
// reachable from anything but loopback must have a token, and the token file
// must be private to its owner (a token others can read is no token).
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "config/load_sections.hpp"
#include "config/loader.hpp"

namespace ovicut::config {
namespace {

bool parse_octets(const std::string& h) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= h.size()) {
    std::size_t j = i;
    int v = 0;
    while (j < h.size() && h[j] >= '0' && h[j] <= '9' && j - i < 3) v = v * 10 + (h[j++] - '0');
    if (j == i || v > 255) return false;
    ++parts;
    if (j == h.size()) break;
    if (h[j] != '.') return false;
    i = j + 1;
  }
  return parts == 4;
}

}  // namespace

bool parse_hmi_listen(const std::string& listen, std::string* host, int* port, std::string* why) {
  const auto colon = listen.rfind(':');
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (colon == std::string::npos || colon == 0) return fail("is not HOST:PORT (expected e.g. \"127.0.0.1:8080\")");
  const std::string h = listen.substr(0, colon), p = listen.substr(colon + 1);
  if (h != "[::1]" && !parse_octets(h))
    return fail("host is not an IPv4 address or [::1] (expected e.g. \"127.0.0.1:8080\")");
  int v = 0;
  if (p.empty() || p.size() > 5) return fail("port is not a number 1..65535");
  for (char c : p) {
    if (c < '0' || c > '9') return fail("port is not a number 1..65535");
    v = v * 10 + (c - '0');
  }
  if (v < 1 || v > 65535) return fail("port is not a number 1..65535");
  if (host) *host = h;
  if (port) *port = v;
  return true;
}

bool hmi_listen_is_loopback(const std::string& listen) {
  std::string h;
  if (!parse_hmi_listen(listen, &h, nullptr, nullptr)) return false;
  return h == "[::1]" || h.rfind("127.", 0) == 0;
}

namespace detail {

void load_hmi(Section s, HmiConfig& h) {
  h.listen = s.optional_string("listen");
  h.token_file = s.optional_string("token_file");
  s.finish();
  std::string why;
  if (!h.listen.empty() && !parse_hmi_listen(h.listen, nullptr, nullptr, &why)) s.fail("listen", why);
  if (!h.listen.empty() && h.token_file.empty() && !hmi_listen_is_loopback(h.listen))
    s.fail("listen", "is not a loopback address and no token_file is set (expected token_file, or 127.0.0.1)");
}

}  // namespace detail

void check_hmi_listen(const HmiConfig& h, const std::string& what) {
  std::string why;
  if (h.listen.empty()) return;
  if (!parse_hmi_listen(h.listen, nullptr, nullptr, &why)) throw ConfigError(what + ": \"" + h.listen + "\" " + why);
  if (h.token_file.empty() && !hmi_listen_is_loopback(h.listen))
    throw ConfigError(what + ": \"" + h.listen + "\" is not a loopback address and [hmi] token_file is not set");
}

std::string read_hmi_token(const std::string& path) {
  auto fail = [&](const std::string& what) -> std::string { throw ConfigError(path + ": hmi.token_file: " + what); };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(std::string("cannot be read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("is not a regular file");
  if ((st.st_mode & 077) != 0) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "mode %04o lets group or others read it (expected 0600 or 0400)",
                  static_cast<unsigned>(st.st_mode & 07777));
    fail(buf);
  }
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) fail("cannot be read");
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  if (line.size() < 16) fail("the token is shorter than 16 characters (expected one line of at least 16)");
  for (char c : line)
    if (c <= ' ' || c > '~') fail("the token has a blank or non-printable character (expected printable ASCII)");
  return line;
}
}  // namespace ovicut::config
