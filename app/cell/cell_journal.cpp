#include "app/cell/cell_journal.hpp"

#include <cstdio>

namespace ovicut::app {

JournalNames cell_journal_names() {
  static const char* states[kStateCount];
  static const char* phases[kPhaseCount];
  for (int i = 0; i < kStateCount; ++i) states[i] = to_string(static_cast<State>(i));
  for (int i = 0; i < kPhaseCount; ++i) phases[i] = to_string(static_cast<Phase>(i));
  return JournalNames{states, kStateCount, phases, kPhaseCount};
}

JournalRecord JournalObserver::base(RecordType t, std::uint32_t carcass, hal::Nanos now) const {
  JournalRecord r;
  r.type = t;
  r.state = static_cast<std::uint8_t>(state_);
  r.phase = static_cast<std::uint8_t>(phase_);
  r.carcass_id = carcass;
  r.mono_ns = now;
  return r;
}

void JournalObserver::on_state(State from, State to, hal::Nanos now) {
  state_ = to;
  JournalRecord r = base(RecordType::StateChange, 0, now);
  r.a = static_cast<std::int32_t>(from);
  r.set_text(to_string(to));
  j_.append(r);
  j_.request_sync();
  if (next_ != nullptr) next_->on_state(from, to, now);
}

void JournalObserver::on_phase(Phase p, std::uint32_t carcass, int index, hal::Nanos now) {
  phase_ = p;
  JournalRecord r = base(RecordType::Phase, carcass, now);
  r.a = index;
  r.set_text(to_string(p));
  j_.append(r);
  j_.request_sync();  // the spec: flushed at each phase change
  if (next_ != nullptr) next_->on_phase(p, carcass, index, now);
}

void JournalObserver::on_alarm(const Alarm& a, const char* rule, const char* reason) {
  JournalRecord r = base(RecordType::Alarm, a.carcass_id, a.time);
  r.code = static_cast<std::uint16_t>(a.code);
  r.a = a.detail;
  // "CODE: reason rule=ID" (the rule last: the MQTT tap reads it to the end).
  const bool has_reason = reason != nullptr && *reason != '\0', has_rule = rule != nullptr && *rule != '\0';
  char text[kJournalTextSize];
  std::snprintf(text, sizeof text, "%s%s%s%s%s", to_string(a.code), has_reason ? ": " : "", has_reason ? reason : "",
                has_rule ? " rule=" : "", has_rule ? rule : "");
  r.set_text(text);
  j_.append(r);
  j_.request_sync();
  if (next_ != nullptr) next_->on_alarm(a, rule, reason);
}

void JournalObserver::on_carcass_start(std::uint32_t carcass, hal::Nanos now) {
  JournalRecord r = base(RecordType::CarcassStart, carcass, now);
  j_.append(r);
  j_.request_sync();
  if (next_ != nullptr) next_->on_carcass_start(carcass, now);
}

void JournalObserver::on_plan(std::uint32_t carcass, const PlanSummary& s, bool ok, const char* error) {
  JournalRecord r = base(RecordType::Plan, carcass, 0);
  r.a = ok ? s.cuts : -1;
  r.b = static_cast<std::int32_t>(s.points_used);
  char text[kJournalTextSize];
  if (ok) {
    std::snprintf(text, sizeof text, "z_neck=%.1f z_foreleg=%.1f z_hindleg=%.1f %.0fms", s.z_neck, s.z_foreleg,
                  s.z_hindleg, s.plan_time_ms);
  } else {
    std::snprintf(text, sizeof text, "refused: %s", error);
  }
  r.set_text(text);
  j_.append(r);
  if (next_ != nullptr) next_->on_plan(carcass, s, ok, error);
}

void JournalObserver::on_cut_done(std::uint32_t carcass, int cut_id, hal::Nanos now) {
  JournalRecord r = base(RecordType::CutDone, carcass, now);
  r.code = static_cast<std::uint16_t>(cut_id);
  r.a = cut_id;
  j_.append(r);
  if (next_ != nullptr) next_->on_cut_done(carcass, cut_id, now);
}

void JournalObserver::on_carcass_end(const CarcassResult& res, hal::Nanos now) {
  JournalRecord r = base(RecordType::CarcassEnd, res.id, now);
  r.a = res.cuts_done;
  r.b = res.completed ? 1 : 0;
  r.set_text(res.completed ? "completed" : "aborted");
  j_.append(r);
  j_.request_sync();
  if (next_ != nullptr) next_->on_carcass_end(res, now);
}

void JournalObserver::on_calibration(const char* what, int index, int count, hal::Nanos now) {
  JournalRecord r = base(RecordType::Calibration, 0, now);
  r.a = index;
  r.b = count;
  r.set_text(what);
  j_.append(r);
  j_.request_sync();
  if (next_ != nullptr) next_->on_calibration(what, index, count, now);
}

}  // namespace ovicut::app
