#include "app/status/status_file_reader.hpp"

#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/journal/journal_format.hpp"

namespace ovicut::app {
namespace {
using nlohmann::json;

const json& need(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("missing key \"") + key + "\"");
  return j.at(key);
}
template <typename T>
T num(const json& j, const char* key) {
  const json& v = need(j, key);
  if (v.is_null()) return T{};
  if (!v.is_number()) throw std::runtime_error(std::string("key \"") + key + "\" is not a number");
  return v.get<T>();
}
std::string text(const json& j, const char* key) {
  const json& v = need(j, key);
  if (!v.is_string()) throw std::runtime_error(std::string("key \"") + key + "\" is not a string");
  return v.get<std::string>();
}

std::string fmt_duration(double s) {
  const auto t = static_cast<long long>(s);
  char b[64];
  std::snprintf(b, sizeof b, "%lldh%02lldm%02llds", t / 3600, (t / 60) % 60, t % 60);
  return b;
}
}  // namespace

Expected<StatusFile, StatusReadError> parse_status_json(const std::string& body, const std::string& origin) {
  StatusFile f;
  try {
    const json j = json::parse(body);
    StatusSnapshot& s = f.snapshot;
    s.set_state(text(j, "state"));
    s.set_mode(text(j, "mode"));
    s.set_phase(text(j, "phase"));
    s.carcass_id = num<std::uint32_t>(j, "carcass_id");
    const json& al = need(j, "alarms");
    if (!al.is_array()) throw std::runtime_error("key \"alarms\" is not an array");
    for (const json& a : al) {
      if (!a.is_string()) throw std::runtime_error("an alarm is not a string");
      s.add_alarm(a.get<std::string>());
    }
    if (j.contains("calibration") && j["calibration"].is_string())  // older writers leave it out
      s.set_calibration(j["calibration"].get<std::string>());
    const json& c = need(j, "counters");
    s.carcasses_completed = num<std::uint64_t>(c, "carcasses_completed");
    s.carcasses_aborted = num<std::uint64_t>(c, "carcasses_aborted");
    s.cuts_done = num<std::uint64_t>(c, "cuts_done");
    s.alarms_raised = num<std::uint64_t>(c, "alarms_raised");
    s.cycle_overruns = num<std::uint64_t>(c, "cycle_overruns");
    if (c.contains("scanner_resent_packets")) {  // older writers leave them out
      s.scanner_resent_packets = num<std::uint64_t>(c, "scanner_resent_packets");
      s.scanner_missing_packets = num<std::uint64_t>(c, "scanner_missing_packets");
      s.scanner_reconnects = num<std::uint64_t>(c, "scanner_reconnects");
    }
    s.last_cycle_time_s = num<double>(j, "last_cycle_time_s");
    s.uptime_s = num<double>(j, "uptime_s");
    const json& cu = need(j, "compute_us");
    s.compute_p99_us = num<double>(cu, "p99");
    s.compute_max_us = num<double>(cu, "max");
    s.sequence = num<std::uint64_t>(j, "sequence");
    f.meta.pid = num<std::int64_t>(j, "pid");
    f.meta.period_ms = num<std::int64_t>(j, "period_ms");
    if (!parse_utc_ns(text(j, "written_at"), f.meta.written_wall_ns))
      throw std::runtime_error("key \"written_at\" is not a UTC time stamp");
  } catch (const std::exception& e) {
    return unexpected(StatusReadError{StatusReadError::Malformed, origin + ": not a status file: " + e.what()});
  }
  return f;
}

Expected<StatusFile, StatusReadError> read_status_file(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    const auto kind = err == ENOENT ? StatusReadError::Missing : StatusReadError::Unreadable;
    return unexpected(StatusReadError{kind, path + ": cannot read the status file: " + std::strerror(err)});
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_status_json(ss.str(), path);
}

bool status_is_live(const StatusFile& f, std::int64_t now_wall_ns, std::string* why) {
  if (f.meta.pid > 0 && ::kill(static_cast<pid_t>(f.meta.pid), 0) != 0 && errno == ESRCH) {
    if (why) *why = "the controller (pid " + std::to_string(f.meta.pid) + ") that wrote it has exited";
    return false;
  }
  const double age_s = static_cast<double>(now_wall_ns - f.meta.written_wall_ns) * 1e-9;
  const double limit_s = 10.0 * static_cast<double>(f.meta.period_ms) * 1e-3 + 1.0;
  if (age_s > limit_s) {
    char b[128];
    std::snprintf(b, sizeof b, "it was last written %.1f s ago (limit %.1f s)", age_s, limit_s);
    if (why) *why = b;
    return false;
  }
  return true;
}

void print_status(const StatusFile& f, std::int64_t now_wall_ns, std::ostream& out) {
  const StatusSnapshot& s = f.snapshot;
  char b[256];
  out << "state:      " << s.state << (s.mode[0] ? std::string(" (") + s.mode + ")" : std::string()) << '\n';
  out << "phase:      " << (s.phase[0] ? s.phase : "-") << '\n';
  out << "carcass:    " << (s.carcass_id ? std::to_string(s.carcass_id) : std::string("none")) << '\n';
  out << "alarms:     ";
  if (s.alarm_count == 0) out << "none";
  for (std::uint32_t i = 0; i < s.alarm_count && i < kStatusMaxAlarms; ++i) out << (i ? ", " : "") << s.alarms[i];
  out << '\n';
  if (s.calibration[0] != '\0') out << "calibration: " << s.calibration << '\n';
  std::snprintf(b, sizeof b, "carcasses:  %llu completed, %llu aborted; %llu cuts done\n",
                static_cast<unsigned long long>(s.carcasses_completed),
                static_cast<unsigned long long>(s.carcasses_aborted), static_cast<unsigned long long>(s.cuts_done));
  out << b;
  std::snprintf(b, sizeof b, "counters:   %llu alarms raised, %llu cycle overruns\n",
                static_cast<unsigned long long>(s.alarms_raised), static_cast<unsigned long long>(s.cycle_overruns));
  out << b;
  std::snprintf(b, sizeof b, "times:      last carcass cycle %.1f s, up %s\n", s.last_cycle_time_s,
                fmt_duration(s.uptime_s).c_str());
  out << b;
  std::snprintf(b, sizeof b, "compute:    p99 %.0f us, max %.0f us per control cycle\n", s.compute_p99_us,
                s.compute_max_us);
  out << b;
  char ts[32];
  const std::size_t n = format_utc_ns(f.meta.written_wall_ns, ts, sizeof ts);
  std::snprintf(b, sizeof b, "written:    %.*s (%.1f s ago) by pid %lld\n", static_cast<int>(n), ts,
                static_cast<double>(now_wall_ns - f.meta.written_wall_ns) * 1e-9, static_cast<long long>(f.meta.pid));
  out << b;
}

}  // namespace ovicut::app
