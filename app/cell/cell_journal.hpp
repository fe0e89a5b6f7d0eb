#pragma once
// JournalObserver: the Cell's events as journal records (app/journal),
// synced to disk at every phase change (the writer thread fsyncs; the cycle
// never waits). Forwards every event to a next observer (terminal, report).
#include "app/cell/cell.hpp"
#include "app/journal/journal.hpp"

namespace ovicut::app {

// The state and phase names for the journal's text form.
JournalNames cell_journal_names();

class JournalObserver final : public CellObserver {
 public:
  JournalObserver(Journal& journal, CellObserver* next) : j_(journal), next_(next) {}
  void set_state(State s) { state_ = s; }

  void on_state(State from, State to, hal::Nanos now) override;
  void on_phase(Phase p, std::uint32_t carcass, int index, hal::Nanos now) override;
  void on_alarm(const Alarm& a, const char* rule, const char* reason) override;
  void on_carcass_start(std::uint32_t carcass, hal::Nanos now) override;
  void on_plan(std::uint32_t carcass, const PlanSummary& s, bool ok, const char* error) override;
  void on_cut_done(std::uint32_t carcass, int cut_id, hal::Nanos now) override;
  void on_carcass_end(const CarcassResult& r, hal::Nanos now) override;
  void on_calibration(const char* what, int index, int count, hal::Nanos now) override;

 private:
  JournalRecord base(RecordType t, std::uint32_t carcass, hal::Nanos now) const;
  Journal& j_;
  CellObserver* next_;
  State state_ = State::Stopped;
  Phase phase_ = Phase::None;
};

}  // namespace ovicut::app
