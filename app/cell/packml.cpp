#include "app/cell/packml.hpp"

#include <cctype>

namespace ovicut::app {

const char* to_string(State s) {
  static constexpr const char* kNames[kStateCount] = {
      "Stopped",   "Resetting",  "Idle",      "Starting",     "Execute",  "Completing", "Complete", "Holding", "Held",
      "Unholding", "Suspending", "Suspended", "Unsuspending", "Stopping", "Aborting",   "Aborted",  "Clearing"};
  return kNames[static_cast<int>(s)];
}

const char* to_string(Command c) {
  static constexpr const char* kNames[kCommandCount] = {"Reset",   "Start",     "Stop",  "Hold", "Unhold",
                                                        "Suspend", "Unsuspend", "Abort", "Clear"};
  return kNames[static_cast<int>(c)];
}

std::optional<Command> command_from_string(const char* name) {
  for (int i = 0; i < kCommandCount; ++i) {
    const char* a = to_string(static_cast<Command>(i));
    const char* b = name;
    while (*a != '\0' && *b != '\0' &&
           std::tolower(static_cast<unsigned char>(*a)) == std::tolower(static_cast<unsigned char>(*b))) {
      ++a;
      ++b;
    }
    if (*a == '\0' && *b == '\0') return static_cast<Command>(i);
  }
  return std::nullopt;
}

std::optional<State> after_command(State s, Command c) {
  using S = State;
  switch (c) {
    case Command::Abort:
      if (s == S::Aborting || s == S::Aborted) return std::nullopt;
      return S::Aborting;
    case Command::Stop:
      if (s == S::Stopped || s == S::Stopping || s == S::Aborting || s == S::Aborted || s == S::Clearing)
        return std::nullopt;
      return S::Stopping;
    case Command::Clear:
      return s == S::Aborted ? std::optional<State>(S::Clearing) : std::nullopt;
    case Command::Reset:
      return (s == S::Stopped || s == S::Complete) ? std::optional<State>(S::Resetting) : std::nullopt;
    case Command::Start:
      return s == S::Idle ? std::optional<State>(S::Starting) : std::nullopt;
    case Command::Hold:
      if (s == S::Execute || s == S::Suspending || s == S::Suspended || s == S::Unsuspending || s == S::Unholding) {
        return S::Holding;
      }
      return std::nullopt;
    case Command::Unhold:
      return s == S::Held ? std::optional<State>(S::Unholding) : std::nullopt;
    case Command::Suspend:
      return s == S::Execute ? std::optional<State>(S::Suspending) : std::nullopt;
    case Command::Unsuspend:
      return s == S::Suspended ? std::optional<State>(S::Unsuspending) : std::nullopt;
  }
  return std::nullopt;
}

std::optional<State> after_complete(State s) {
  using S = State;
  switch (s) {
    case S::Resetting:
      return S::Idle;
    case S::Starting:
      return S::Execute;
    case S::Execute:
      return S::Completing;
    case S::Completing:
      return S::Complete;
    case S::Holding:
      return S::Held;
    case S::Unholding:
      return S::Execute;
    case S::Suspending:
      return S::Suspended;
    case S::Unsuspending:
      return S::Execute;
    case S::Stopping:
      return S::Stopped;
    case S::Aborting:
      return S::Aborted;
    case S::Clearing:
      return S::Stopped;
    default:
      return std::nullopt;
  }
}

bool is_acting(State s) {
  using S = State;
  return s == S::Resetting || s == S::Starting || s == S::Completing || s == S::Holding || s == S::Unholding ||
         s == S::Suspending || s == S::Unsuspending || s == S::Stopping || s == S::Aborting || s == S::Clearing;
}

}  // namespace ovicut::app
