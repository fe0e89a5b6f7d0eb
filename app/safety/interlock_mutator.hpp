#pragma once
// InterlockMutator: where the Cell applies an InterlockMutation (a friend of
// the Cell, so that the hooks stay out of the Cell's own code: each hook is
// one call that returns at once when the Cell has no mutation).
#include "app/safety/interlocks.hpp"
#include "drivers/valve_terminal/valve_terminal.hpp"
#include "hal/clock.hpp"

namespace ovicut::app {

class Cell;

struct InterlockMutator {
  // After the inputs are read: the causes the mutant is blind to read healthy.
  static void blind(Cell& c);
  // An alarm raised for the mutated rule is dropped (no reaction).
  static bool drops(const Cell& c, const char* rule);
  // The gate: the interlock table, without the mutated rule.
  static const InterlockRule* gate(const Cell& c, const Request& r);
  // After the state machine: the forbidden command, once.
  static void act(Cell& c, hal::Nanos now);
  // Before the coils are checked: forced coils; whether I5's check is skipped.
  static bool outputs(Cell& c, drivers::VtOutputs& out);
  // "RT": an interrupted cut is parked without its retract.
  static bool skips_retract(const Cell& c);
};

}  // namespace ovicut::app
