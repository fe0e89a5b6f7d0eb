#include "app/status/status_json.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include "app/journal/journal_format.hpp"
#include "app/support/bounded_writer.hpp"

namespace ovicut::app {
namespace {

// JSON on top of the bounded writer: escaped strings, null for non-finite numbers.
class Out : public BoundedWriter {
 public:
  using BoundedWriter::BoundedWriter;
  void str(const char* s, std::size_t max) {
    put('"');
    for (std::size_t i = 0; i < max && s[i] != '\0'; ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c == '"' || c == '\\') {
        put('\\');
        put(static_cast<char>(c));
      } else if (c < 0x20 || c >= 0x7f) {
        put("\\u00");
        hex_digit(c >> 4U);
        hex_digit(c);
      } else {
        put(static_cast<char>(c));
      }
    }
    put('"');
  }
  void real(double v) {
    if (!std::isfinite(v)) {
      put("null");
      return;
    }
    num(v);
  }
  void key(std::string_view k) {
    put('"');
    put(k);
    put("\":");
  }
};

}  // namespace

std::size_t format_status_json(const StatusSnapshot& s, const StatusMeta& m, char* buf, std::size_t cap) {
  if (cap < kStatusJsonMax) return 0;
  Out o(buf, cap);
  o.put('{');
  o.key("state");
  o.str(s.state, sizeof s.state);
  o.put(',');
  o.key("mode");
  o.str(s.mode, sizeof s.mode);
  o.put(',');
  o.key("phase");
  o.str(s.phase, sizeof s.phase);
  o.put(',');
  o.key("carcass_id");
  o.num(s.carcass_id);
  o.put(',');
  o.key("alarms");
  o.put('[');
  const std::uint32_t n = s.alarm_count < kStatusMaxAlarms ? s.alarm_count : kStatusMaxAlarms;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i) o.put(',');
    o.str(s.alarms[i], kStatusAlarmSize);
  }
  o.put("],");
  if (s.calibration[0] != '\0') {  // absent from files of older writers
    o.key("calibration");
    o.str(s.calibration, sizeof s.calibration);
    o.put(',');
  }
  o.key("counters");
  o.put('{');
  o.key("carcasses_completed");
  o.num(s.carcasses_completed);
  o.put(',');
  o.key("carcasses_aborted");
  o.num(s.carcasses_aborted);
  o.put(',');
  o.key("cuts_done");
  o.num(s.cuts_done);
  o.put(',');
  o.key("alarms_raised");
  o.num(s.alarms_raised);
  o.put(',');
  o.key("cycle_overruns");
  o.num(s.cycle_overruns);
  o.put(',');
  o.key("scanner_resent_packets");
  o.num(s.scanner_resent_packets);
  o.put(',');
  o.key("scanner_missing_packets");
  o.num(s.scanner_missing_packets);
  o.put(',');
  o.key("scanner_reconnects");
  o.num(s.scanner_reconnects);
  o.put("},");
  o.key("last_cycle_time_s");
  o.real(s.last_cycle_time_s);
  o.put(',');
  o.key("uptime_s");
  o.real(s.uptime_s);
  o.put(',');
  o.key("compute_us");
  o.put('{');
  o.key("p99");
  o.real(s.compute_p99_us);
  o.put(',');
  o.key("max");
  o.real(s.compute_max_us);
  o.put("},");
  o.key("sequence");
  o.num(s.sequence);
  o.put(',');
  o.key("pid");
  o.num(m.pid);
  o.put(',');
  char ts[32];
  const std::size_t tn = format_utc_ns(m.written_wall_ns, ts, sizeof ts);
  o.key("written_at");
  o.put('"');
  o.put(std::string_view(ts, tn));
  o.put("\",");
  o.key("period_ms");
  o.num(m.period_ms);
  o.put("}\n");
  return o.ok() ? o.size() : 0;
}

}  // namespace ovicut::app
