#pragma once
// The topics of one cell under its ISA-95 prefix (docs/mqtt.md).
#include <string>

#include "config/cell_config.hpp"

namespace ovicut::mqtt {

struct Topics {
  std::string prefix;  // "site/area/line/cell/"
  std::string status, online, birth, alarms, cycles, counters;

  static Topics of(const config::MqttConfig& m) {
    Topics t;
    t.prefix = m.site + "/" + m.area + "/" + m.line + "/" + m.cell + "/";
    t.status = t.prefix + "status";
    t.online = t.prefix + "online";
    t.birth = t.prefix + "birth";
    t.alarms = t.prefix + "alarms";
    t.cycles = t.prefix + "cycles";
    t.counters = t.prefix + "counters";
    return t;
  }
};

}  // namespace ovicut::mqtt
