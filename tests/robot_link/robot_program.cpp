// robot_link_vcan_robot: the robot simulator in its own process, over
// SocketCAN or UDP. Prints "ROBOT_SIM: listening port=P" (P: the UDP port, 0
// for CAN), then runs until the controller, once heard, has been silent for
// 1.5 s, or --seconds (default 60) have passed. Exit 0; 2 on a bad start.
#include <cstdio>

#include "link_fixture.hpp"
#include "transport.hpp"

int main(int argc, char** argv) {
  using namespace ovicut;
  hal::SystemClock clock;
  test::Transport t = test::open_transport(argc, argv, clock);
  if (!t.bus) {
    std::fprintf(stderr, "robot_link_vcan_robot: %s\n", t.error.c_str());
    return 2;
  }
  const double seconds = test::arg_double(argc, argv, "--seconds", 60);
  const double scale = test::arg_double(argc, argv, "--speed-scale", 4);
  sim::RobotSimulator robot(test::robot_config(scale), *t.bus);
  std::printf("ROBOT_SIM: listening port=%u\n", t.udp ? t.udp->local_port() : 0u);
  std::fflush(stdout);
  const hal::Nanos start = clock.now();
  hal::Nanos silent_since = 0;
  bool heard = false;
  while (clock.now() - start < static_cast<hal::Nanos>(seconds * 1e9)) {
    robot.step(clock.now());
    if (robot.controller_alive()) {
      heard = true;
      silent_since = clock.now();
    } else if (heard && clock.now() - silent_since > hal::ms_to_ns(1500)) {
      break;
    }
    t.wait(1);
  }
  std::printf("ROBOT_SIM: done, %llu commands executed, %llu frames rejected\n",
              static_cast<unsigned long long>(robot.commands_executed()),
              static_cast<unsigned long long>(robot.frames_rejected()));
  return 0;
}
