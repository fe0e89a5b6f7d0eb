#pragma once
// The retained `status` and `counters` payloads from a StatusSnapshot
// (docs/mqtt.md). Without a time stamp, so that "changed" is a string compare;
// the publisher adds "time" when it sends.
#include <nlohmann/json.hpp>

#include "app/status/status_snapshot.hpp"

namespace ovicut::mqtt {

nlohmann::json status_message(const app::StatusSnapshot& s);
// PackML Admin tag names where they exist (ProdProcessedCount, ProdDefectiveCount).
nlohmann::json counters_message(const app::StatusSnapshot& s);

}  // namespace ovicut::mqtt
