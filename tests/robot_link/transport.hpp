#pragma once
// Command-line transport selection of the two-process programs:
//   --can IFACE              SocketCAN (vcan0 in the qemu guest)
//   --udp LOCAL REMOTE       UDP on loopback, HOST:PORT each (hal/linux/udp_can_bus.hpp)
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "hal/linux/socketcan_bus.hpp"
#include "hal/linux/udp_can_bus.hpp"

namespace ovicut::test {

struct Transport {
  std::unique_ptr<hal::SocketCanBus> can;
  std::unique_ptr<hal::UdpCanBus> udp;
  hal::CanBus* bus = nullptr;
  std::string error;
  void wait(int ms) {
    if (can) can->wait_readable(ms);
    if (udp) udp->wait_readable(ms);
  }
};

// Parses argv[i..]; returns the transport or error set. `used` = args consumed.
inline Transport open_transport(int argc, char** argv, const hal::Clock& clock) {
  Transport t;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
      hal::SocketCanOptions o;
      o.interface = argv[i + 1];
      t.can = std::make_unique<hal::SocketCanBus>(o, clock);
      if (auto r = t.can->open(); !r) {
        t.error =
            std::string("cannot open ") + o.interface + ": " + r.error().what + ": " + std::strerror(r.error().err);
        return t;
      }
      t.bus = t.can.get();
      return t;
    }
    if (std::strcmp(argv[i], "--udp") == 0 && i + 2 < argc) {
      t.udp = std::make_unique<hal::UdpCanBus>(clock);
      if (auto r = t.udp->open(argv[i + 1], argv[i + 2]); !r) {
        t.error = std::string("cannot open udp: ") + r.error().what;
        return t;
      }
      t.bus = t.udp.get();
      return t;
    }
  }
  t.error = "usage: --can IFACE | --udp LOCAL REMOTE";
  return t;
}

inline double arg_double(int argc, char** argv, const char* name, double def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  return def;
}

}  // namespace ovicut::test
