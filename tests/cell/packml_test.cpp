#include <gtest/gtest.h>

#include "app/cell/packml.hpp"

using namespace ovicut::app;

TEST(PackML, NormalRunAndComplete) {
  EXPECT_EQ(after_command(State::Stopped, Command::Reset), State::Resetting);
  EXPECT_EQ(after_complete(State::Resetting), State::Idle);
  EXPECT_EQ(after_command(State::Idle, Command::Start), State::Starting);
  EXPECT_EQ(after_complete(State::Starting), State::Execute);
  EXPECT_EQ(after_complete(State::Execute), State::Completing);
  EXPECT_EQ(after_complete(State::Completing), State::Complete);
  EXPECT_EQ(after_command(State::Complete, Command::Reset), State::Resetting);
}

TEST(PackML, HoldSuspendAbortStop) {
  EXPECT_EQ(after_command(State::Execute, Command::Hold), State::Holding);
  EXPECT_EQ(after_complete(State::Holding), State::Held);
  EXPECT_EQ(after_command(State::Held, Command::Unhold), State::Unholding);
  EXPECT_EQ(after_complete(State::Unholding), State::Execute);
  EXPECT_EQ(after_command(State::Execute, Command::Suspend), State::Suspending);
  EXPECT_EQ(after_complete(State::Suspending), State::Suspended);
  EXPECT_EQ(after_command(State::Suspended, Command::Unsuspend), State::Unsuspending);
  EXPECT_EQ(after_command(State::Suspended, Command::Hold), State::Holding);
  EXPECT_EQ(after_command(State::Aborted, Command::Clear), State::Clearing);
  EXPECT_EQ(after_complete(State::Clearing), State::Stopped);
}

// Abort is allowed from every state but Aborting/Aborted; Stop from every state
// but the stopped and aborted ones; nothing else leaves Aborted but Clear.
TEST(PackML, EveryStateAgainstEveryCommand) {
  for (int s = 0; s < kStateCount; ++s) {
    const auto st = static_cast<State>(s);
    for (int c = 0; c < kCommandCount; ++c) {
      const auto cmd = static_cast<Command>(c);
      const auto next = after_command(st, cmd);
      if (cmd == Command::Abort) {
        EXPECT_EQ(next.has_value(), st != State::Aborting && st != State::Aborted) << to_string(st);
      }
      if (st == State::Aborted && cmd != Command::Clear) {
        EXPECT_FALSE(next.has_value()) << to_string(cmd);
      }
      if (cmd == Command::Start) {
        EXPECT_EQ(next.has_value(), st == State::Idle) << to_string(st);
      }
      if (next) {
        EXPECT_TRUE(is_acting(*next)) << to_string(st) << " " << to_string(cmd);
      }
    }
    // acting states complete by themselves; Execute completes only when the cell says so
    EXPECT_EQ(is_acting(st), after_complete(st).has_value() && st != State::Execute) << to_string(st);
  }
}

TEST(PackML, CommandNames) {
  EXPECT_EQ(command_from_string("unhold"), Command::Unhold);
  EXPECT_EQ(command_from_string("ABORT"), Command::Abort);
  EXPECT_FALSE(command_from_string("Abor").has_value());
  EXPECT_FALSE(command_from_string("Aborts").has_value());
  EXPECT_STREQ(to_string(State::Unsuspending), "Unsuspending");
}
