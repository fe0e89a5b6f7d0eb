#pragma once
// AlarmBoard: the active alarms as the page shows them, with the time the
// HMI first saw each (within one status period of its raising: the status
// snapshot carries codes only) and whether an operator acknowledged it, and
// who. Acknowledging does not clear an alarm (ISA-18.2): it stays on the
// board until the cell clears it (Reset, Clear or Unhold once the cause is
// gone). Only the HMI's watcher thread updates it; readers copy (mutex).
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "app/status/status_snapshot.hpp"

namespace ovicut::hmi {

struct BoardAlarm {
  std::string code;  // "PRESSURE_LOW"
  std::string text;  // the operator's line (alarms.cpp)
  std::string reaction;
  std::int64_t since_wall_ns = 0;
  bool acknowledged = false;
  std::string acknowledged_by;  // "hmi 127.0.0.1:51234"
};

class AlarmBoard {
 public:
  // Takes the snapshot's active codes: new ones are added (seen now), gone ones removed.
  void update(const app::StatusSnapshot& s, std::int64_t now_wall_ns);
  // False when the code is not on the board.
  bool acknowledge(const std::string& code, const std::string& by);
  [[nodiscard]] bool active(const std::string& code) const;
  [[nodiscard]] std::vector<BoardAlarm> alarms() const;

 private:
  mutable std::mutex mu_;
  std::vector<BoardAlarm> alarms_;
};

}  // namespace ovicut::hmi
