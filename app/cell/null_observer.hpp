#pragma once
// A CellObserver that ignores every event: the end of an observer chain
// (JournalObserver forwards to the next observer).
#include "app/cell/cell.hpp"

namespace ovicut::app {

class NullObserver final : public CellObserver {
 public:
  void on_state(State, State, hal::Nanos) override {}
  void on_phase(Phase, std::uint32_t, int, hal::Nanos) override {}
  void on_alarm(const Alarm&, const char*, const char*) override {}
  void on_carcass_start(std::uint32_t, hal::Nanos) override {}
  void on_plan(std::uint32_t, const PlanSummary&, bool, const char*) override {}
  void on_cut_done(std::uint32_t, int, hal::Nanos) override {}
  void on_carcass_end(const CarcassResult&, hal::Nanos) override {}
};

}  // namespace ovicut::app
