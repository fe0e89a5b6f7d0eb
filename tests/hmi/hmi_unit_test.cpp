// The HMI's parts on their own: the token gate (constant-time compare, the
// back-off), the control line with its source, the commands a state allows,
// the alarm board, and a command applied and journaled with its source.
#include <gtest/gtest.h>

#include <string>

#include "app/control/control_request.hpp"
#include "app/status/status_snapshot.hpp"
#include "app/hmi/alarm_board.hpp"
#include "app/hmi/hmi_view.hpp"
#include "app/hmi/token_gate.hpp"

using namespace ovicut;

TEST(TokenGate, ConstantTimeEqualityComparesEveryByte) {
  EXPECT_TRUE(hmi::equal_constant_time("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(hmi::equal_constant_time("0123456789abcdef", "0123456789abcdeg"));
  EXPECT_FALSE(hmi::equal_constant_time("0123456789abcdef", "0123456789abcde"));
  EXPECT_FALSE(hmi::equal_constant_time("", "x"));
  EXPECT_TRUE(hmi::equal_constant_time("", ""));
}

TEST(TokenGate, RightWrongMissingAndNone) {
  hmi::TokenGate g("0123456789abcdef");
  int retry = 0;
  EXPECT_EQ(g.check("Bearer 0123456789abcdef", "127.0.0.1", 0, &retry), hmi::TokenVerdict::Ok);
  EXPECT_EQ(g.check("", "127.0.0.1", 0, &retry), hmi::TokenVerdict::Missing);
  EXPECT_EQ(g.check("Basic abc", "127.0.0.1", 0, &retry), hmi::TokenVerdict::Missing);
  EXPECT_EQ(g.check("Bearer 0123456789abcdeX", "127.0.0.1", 0, &retry), hmi::TokenVerdict::Wrong);
  hmi::TokenGate none("");
  EXPECT_EQ(none.check("Bearer anything", "127.0.0.1", 0, &retry), hmi::TokenVerdict::NoToken);
}

TEST(TokenGate, BacksOffAfterThreeWrongTokensAndDoublesPerAddress) {
  hmi::TokenGate g("0123456789abcdef");
  int retry = 0;
  const char* right = "Bearer 0123456789abcdef";
  for (int k = 0; k < 3; ++k) EXPECT_EQ(g.check("Bearer wrong", "10.0.0.5", 1000, &retry), hmi::TokenVerdict::Wrong);
  EXPECT_EQ(retry, 1);
  // Even the right token waits, from that address only.
  EXPECT_EQ(g.check(right, "10.0.0.5", 1500, &retry), hmi::TokenVerdict::BackedOff);
  EXPECT_EQ(g.check(right, "10.0.0.6", 1500, &retry), hmi::TokenVerdict::Ok);
  // Once the wait is over: another wrong one doubles it.
  EXPECT_EQ(g.check("Bearer wrong", "10.0.0.5", 2001, &retry), hmi::TokenVerdict::Wrong);
  EXPECT_EQ(retry, 2);
  EXPECT_EQ(g.check(right, "10.0.0.5", 3000, &retry), hmi::TokenVerdict::BackedOff);
  for (std::int64_t t = 4100; t < 200000; t += 40000) (void)g.check("Bearer wrong", "10.0.0.5", t, &retry);
  EXPECT_EQ(retry, 30) << "capped at 30 s";
  // The right token after the wait resets the count.
  EXPECT_EQ(g.check(right, "10.0.0.5", 400000, &retry), hmi::TokenVerdict::Ok);
  EXPECT_EQ(g.check("Bearer wrong", "10.0.0.5", 400001, &retry), hmi::TokenVerdict::Wrong);
  EXPECT_EQ(g.check(right, "10.0.0.5", 400002, &retry), hmi::TokenVerdict::Ok);
}

TEST(ControlLine, SourceAndAcknowledge) {
  app::ControlRequest r;
  ASSERT_TRUE(app::parse_control_line("start", r));
  EXPECT_EQ(r.command, app::ControlCommand::Start);
  EXPECT_STREQ(r.source, "ctl");
  ASSERT_TRUE(app::parse_control_line("Hold from hmi 127.0.0.1:40122", r));
  EXPECT_EQ(r.command, app::ControlCommand::Hold);
  EXPECT_STREQ(r.source, "hmi 127.0.0.1:40122");
  ASSERT_TRUE(app::parse_control_line("Acknowledge PRESSURE_LOW from hmi 10.0.0.7:5", r));
  EXPECT_EQ(r.command, app::ControlCommand::Acknowledge);
  EXPECT_STREQ(r.alarm, "PRESSURE_LOW");
  EXPECT_STREQ(r.source, "hmi 10.0.0.7:5");
  EXPECT_FALSE(app::parse_control_line("Acknowledge", r)) << "needs the code";
  EXPECT_FALSE(app::parse_control_line("Acknowledge pressure low", r));
  EXPECT_FALSE(app::parse_control_line("Start now", r));
  EXPECT_FALSE(app::parse_control_line("Start from", r));
  EXPECT_FALSE(app::parse_control_line("Launch", r));
  EXPECT_FALSE(app::parse_control_line("Start from " + std::string(60, 'x'), r)) << "source too long";
}

TEST(HmiView, CommandsTheStateAllows) {
  const auto stopped = hmi::allowed_commands("Stopped");
  EXPECT_NE(std::find(stopped.begin(), stopped.end(), "Reset"), stopped.end());
  EXPECT_EQ(std::find(stopped.begin(), stopped.end(), "Start"), stopped.end());
  const auto idle = hmi::allowed_commands("Idle");
  EXPECT_NE(std::find(idle.begin(), idle.end(), "Start"), idle.end());
  const auto held = hmi::allowed_commands("Held");
  EXPECT_NE(std::find(held.begin(), held.end(), "Unhold"), held.end());
  EXPECT_TRUE(hmi::allowed_commands("NoSuchState").empty());
}

TEST(HmiView, CalibrationCommandsOnlyWhileNothingRuns) {
  const auto has = [](const std::vector<std::string>& v, const char* c) {
    return std::find(v.begin(), v.end(), c) != v.end();
  };
  for (const char* state : {"Stopped", "Idle", "Complete"}) {
    const auto a = hmi::allowed_commands(state);
    EXPECT_TRUE(has(a, "Calibrate") && has(a, "CalibrationRollback")) << state;
  }
  for (const char* state : {"Execute", "Held", "Starting", "Aborted", "Suspended"}) {
    const auto a = hmi::allowed_commands(state);
    EXPECT_FALSE(has(a, "Calibrate") || has(a, "CalibrationRollback")) << state;
  }
}

TEST(AlarmBoard, KeepsFirstSeenTimeAndAcknowledgementUntilCleared) {
  hmi::AlarmBoard b;
  app::StatusSnapshot s;
  s.add_alarm("PRESSURE_LOW");
  b.update(s, 1000);
  s.add_alarm("SCAN_FAILED");
  b.update(s, 2000);
  auto a = b.alarms();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].since_wall_ns, 1000);
  EXPECT_FALSE(a[0].text.empty());
  EXPECT_TRUE(b.acknowledge("PRESSURE_LOW", "hmi 127.0.0.1:1"));
  EXPECT_FALSE(b.acknowledge("GUARD_OPEN", "hmi 127.0.0.1:1"));
  b.update(s, 3000);
  a = b.alarms();
  EXPECT_TRUE(a[0].acknowledged);
  EXPECT_EQ(a[0].acknowledged_by, "hmi 127.0.0.1:1");
  EXPECT_FALSE(a[1].acknowledged);
  s.clear_alarms();
  b.update(s, 4000);
  EXPECT_TRUE(b.alarms().empty());
  s.add_alarm("PRESSURE_LOW");  // raised again: a new alarm, not acknowledged
  b.update(s, 5000);
  ASSERT_EQ(b.alarms().size(), 1u);
  EXPECT_FALSE(b.alarms()[0].acknowledged);
  EXPECT_EQ(b.alarms()[0].since_wall_ns, 5000);
}
