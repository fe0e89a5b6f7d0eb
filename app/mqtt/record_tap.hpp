#pragma once
// RecordTap: turns the journal's records into the outbox's messages, on the
// journal's writer thread (app/journal/journal.hpp, JournalTap), so the
// cycle hands nothing new to anyone: what it journals is what is published.
//
// - carcass_start .. carcass_end: one `cycles` message per carcass (id,
//   result, cuts, cycle and phase times, landmarks, plan statistics, the
//   calibration's date);
// - alarm: an `alarms` message "raised"; an accepted Acknowledge command:
//   "acknowledged" (cleared alarms come from the status, StatusWatch).
// The outbox is fsynced when the journal is (on_synced).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "app/journal/journal.hpp"
#include "app/mqtt/outbox.hpp"
#include "app/mqtt/topics.hpp"

namespace ovicut::mqtt {

class RecordTap final : public app::JournalTap {
 public:
  RecordTap(Outbox& outbox, const Topics& topics, std::string calibration_date)
      : outbox_(outbox), topics_(topics), calibration_date_(std::move(calibration_date)) {}

  void on_record(const app::JournalRecord& r) override;
  void on_synced() override { outbox_.sync(); }

 private:
  struct Cycle {
    bool open = false;
    std::uint32_t id = 0;
    std::int64_t start_mono = 0, start_wall = 0;
    std::int64_t phase_mono = 0;
    std::string phase;
    std::map<std::string, double> phase_s;
    std::vector<int> cuts;
    nlohmann::json plan;
    nlohmann::json landmarks;
  };
  void close_phase(std::int64_t mono);

  Outbox& outbox_;
  const Topics& topics_;
  std::string calibration_date_;
  Cycle c_;
};

}  // namespace ovicut::mqtt
