#include "app/mqtt/record_tap.hpp"

#include <cstdio>
#include <cstring>

#include "app/control/control_request.hpp"
#include "app/mqtt/mqtt_time.hpp"
#include "app/safety/alarms.hpp"

namespace ovicut::mqtt {
namespace {

std::string text_of(const app::JournalRecord& r) { return std::string(r.text, ::strnlen(r.text, sizeof r.text)); }

const char* alarm_code(std::uint16_t code) {
  return code < app::kAlarmCodeCount ? app::to_string(static_cast<app::AlarmCode>(code)) : "UNKNOWN";
}

}  // namespace

void RecordTap::close_phase(std::int64_t mono) {
  if (!c_.phase.empty()) c_.phase_s[c_.phase] += static_cast<double>(mono - c_.phase_mono) * 1e-9;
  c_.phase.clear();
}

void RecordTap::on_record(const app::JournalRecord& r) {
  using app::RecordType;
  switch (r.type) {
    case RecordType::CarcassStart:
      c_ = Cycle{};
      c_.open = true;
      c_.id = r.carcass_id;
      c_.start_mono = r.mono_ns;
      c_.start_wall = r.wall_ns;
      break;
    case RecordType::Phase:
      if (!c_.open || r.carcass_id != c_.id) break;
      close_phase(r.mono_ns);
      c_.phase = text_of(r);
      c_.phase_mono = r.mono_ns;
      break;
    case RecordType::Plan: {
      if (!c_.open || r.carcass_id != c_.id) break;
      const std::string t = text_of(r);
      if (r.a >= 0) {
        double neck = 0, fore = 0, hind = 0, ms = 0;
        if (std::sscanf(t.c_str(), "z_neck=%lf z_foreleg=%lf z_hindleg=%lf %lfms", &neck, &fore, &hind, &ms) == 4) {
          c_.landmarks = {{"z_neck_mm", neck}, {"z_foreleg_mm", fore}, {"z_hindleg_mm", hind}};
          c_.plan = {{"accepted", true}, {"cuts_planned", r.a}, {"points_used", r.b}, {"plan_time_ms", ms}};
        }
      } else {
        c_.plan = {{"accepted", false}, {"points_used", r.b}, {"refused", t}};
      }
      break;
    }
    case RecordType::CutDone:
      if (c_.open && r.carcass_id == c_.id) c_.cuts.push_back(r.a);
      break;
    case RecordType::CarcassEnd: {
      if (!c_.open || r.carcass_id != c_.id) break;
      close_phase(r.mono_ns);
      nlohmann::json phases = nlohmann::json::object();
      for (const auto& [name, s] : c_.phase_s) phases[name] = s;
      nlohmann::json m = {{"carcass_id", r.carcass_id},
                          {"result", r.b != 0 ? "completed" : "aborted"},
                          {"cuts_done", r.a},
                          {"cuts", c_.cuts},
                          {"cycle_time_s", static_cast<double>(r.mono_ns - c_.start_mono) * 1e-9},
                          {"phase_times_s", phases},
                          {"landmarks", c_.landmarks},
                          {"plan", c_.plan},
                          {"calibration_date", calibration_date_},
                          {"start", iso8601_ms(c_.start_wall)},
                          {"end", iso8601_ms(r.wall_ns)}};
      (void)outbox_.append(topics_.cycles, std::move(m));
      c_ = Cycle{};
      break;
    }
    case RecordType::Alarm: {
      // The journal's text: "CODE: reason rule=ID", each part optional.
      const std::string t = text_of(r);
      const auto rule = t.find(" rule=");
      const auto colon = t.find(": ");
      const std::string reason =
          colon == std::string::npos || colon > rule ? std::string() : t.substr(colon + 2, rule - colon - 2);
      nlohmann::json m = {
          {"event", "raised"},
          {"code", alarm_code(r.code)},
          {"text", r.code < app::kAlarmCodeCount ? app::alarm_info(static_cast<app::AlarmCode>(r.code)).operator_text
                                                 : t.c_str()},
          {"rule", rule == std::string::npos ? std::string() : t.substr(rule + 6)},
          {"reason", reason},
          {"detail", r.a},
          {"time", iso8601_ms(r.wall_ns)},
          {"carcass_id", r.carcass_id}};
      (void)outbox_.append(topics_.alarms, std::move(m));
      break;
    }
    case RecordType::Command: {
      // "Acknowledge CODE from SOURCE: accepted"
      if (r.code != static_cast<std::uint16_t>(app::ControlCommand::Acknowledge) || r.a != 1) break;
      const std::string t = text_of(r);
      char code[48] = {}, source[64] = {};
      if (std::sscanf(t.c_str(), "%*s %47s from %63[^:]", code, source) != 2) break;
      nlohmann::json m = {{"event", "acknowledged"},
                          {"code", code},
                          {"text", std::string("acknowledged by ") + source},
                          {"time", iso8601_ms(r.wall_ns)},
                          {"carcass_id", r.carcass_id}};
      (void)outbox_.append(topics_.alarms, std::move(m));
      break;
    }
    default:
      break;
  }
}

}  // namespace ovicut::mqtt
