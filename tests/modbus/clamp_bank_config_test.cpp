// ClampBank::configure(): the clamp timings must leave room for a debounced
// limit switch, or every healthy close would fault with StrokeTimeout.
#include <gtest/gtest.h>

#include "config/cell_config.hpp"
#include "drivers/clamp_bank/clamp_bank.hpp"

namespace ovicut {
namespace {

TEST(ClampBankConfig, TheShippedTimingsConfigure) {
  const config::CellConfig cfg;
  EXPECT_TRUE(drivers::ClampBank(cfg.valve_terminal, cfg.safety.debounce_ms).configure().has_value());
}

TEST(ClampBankConfig, AStrokeTimeoutWithinPulsePlusDebounceIsRefused) {
  config::ValveTerminalConfig vt;
  vt.pulse_ms = 200;
  vt.stroke_timeout_ms = 250;  // the loader accepts it (> pulse); the debounce makes it impossible
  const auto r = drivers::ClampBank(vt, 50).configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, drivers::DriverErrorCode::BadSetting);
  EXPECT_EQ(r.error().message(),
            "valve_terminal.stroke_timeout_ms: 250 ms is not longer than pulse_ms + safety.debounce_ms (250 ms)");
  vt.stroke_timeout_ms = 251;
  EXPECT_TRUE(drivers::ClampBank(vt, 50).configure().has_value());
}

TEST(ClampBankConfig, NegativePressureLimitsAreRefused) {
  config::ValveTerminalConfig vt;
  vt.min_clamp_pressure_kpa = -1;
  const auto r = drivers::ClampBank(vt).configure();
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message().find("min_clamp_pressure_kpa"), std::string_view::npos);
}

}  // namespace
}  // namespace ovicut
