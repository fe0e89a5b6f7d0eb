// robot_link_vcan_controller: RobotLink driving the robot simulator of
// another process through every command (scenario.cpp), over SocketCAN or
// UDP. Prints one line "ROBOT_LINK_VCAN: PASS ..." or "ROBOT_LINK_VCAN: FAIL
// <step>"; exit 0 on pass, 1 on failure, 2 on a bad start. Bounded by
// --seconds (default 60).
#include <cstdio>

#include "link_fixture.hpp"
#include "scenario.hpp"
#include "transport.hpp"

namespace {
struct AllowAll final : ovicut::drivers::CommandGate {
  bool permit(const ovicut::drivers::RobotLink&, ovicut::drivers::RobotCommand, int) override { return true; }
};
}  // namespace

int main(int argc, char** argv) {
  using namespace ovicut;
  hal::SystemClock clock;
  test::Transport t = test::open_transport(argc, argv, clock);
  if (!t.bus) {
    std::fprintf(stderr, "robot_link_vcan_controller: %s\n", t.error.c_str());
    return 2;
  }
  const double seconds = test::arg_double(argc, argv, "--seconds", 60);
  AllowAll gate;
  drivers::RobotLink link(test::link_config(), *t.bus, gate);
  if (!link.configure()) {
    std::fprintf(stderr, "controller_program: the link does not configure\n");
    return 1;
  }
  const hal::Nanos start = clock.now();
  bool over = false;
  hal::Nanos bump = 0;
  auto tick = [&] {
    t.wait(1);
    const hal::Nanos now = clock.now();
    link.step(now);
    if (now - start > static_cast<hal::Nanos>(seconds * 1e9)) over = true;
    if (over) bump += static_cast<hal::Nanos>(3600e9);  // ends every wait at once
    return now + bump;
  };
  const test::ScenarioResult r = test::run_link_scenario(link, test::robot_config(), tick);
  const auto& c = link.counters();
  std::printf("ROBOT_LINK_VCAN: %s %s (tx %llu, rx %llu, bad crc %llu, stale %llu)\n", r.ok ? "PASS" : "FAIL",
              over ? "time limit reached" : r.message.c_str(), static_cast<unsigned long long>(c.tx_frames),
              static_cast<unsigned long long>(c.rx_frames), static_cast<unsigned long long>(c.rx_bad_crc),
              static_cast<unsigned long long>(c.rx_stale));
  return r.ok ? 0 : 1;
}
