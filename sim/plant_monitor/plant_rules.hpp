#pragma once
// The rules of spec cell.md's interlock table as the plant monitor names
// them, and what a run could not monitor.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace ovicut::sim {

// RT is not in cell.md's table: retract before park (docs/cell.md), the cutting
// robot stopped with its blade in the carcass leaves it only by a Retract.
enum class PlantRule : std::uint8_t { I1, I2, I3, I4, I5, I6, I7, I8, I9, C1, RT };
inline constexpr std::size_t kPlantRuleCount = 11;
inline constexpr std::array<const char*, kPlantRuleCount> kPlantRuleNames = {"I1", "I2", "I3", "I4", "I5", "I6",
                                                                             "I7", "I8", "I9", "C1", "RT"};

constexpr std::size_t index(PlantRule r) { return static_cast<std::size_t>(r); }
inline const char* to_string(PlantRule r) { return kPlantRuleNames[index(r)]; }

// Per rule: judged fully, in part, or not at all by this run's view.
enum class Watched : std::uint8_t { Fully, Partly, Not };

struct PlantCoverage {
  std::array<Watched, kPlantRuleCount> rule{};  // Fully by default
  std::string why;                              // "" when every rule is fully watched

  [[nodiscard]] bool complete() const {
    for (auto w : rule)
      if (w != Watched::Fully) return false;
    return true;
  }
  // "I1 I2 ..." of the rules in state w.
  [[nodiscard]] std::string list(Watched w) const {
    std::string s;
    for (std::size_t i = 0; i < kPlantRuleCount; ++i) {
      if (rule[i] != w) continue;
      if (!s.empty()) s += ' ';
      s += kPlantRuleNames[i];
    }
    return s;
  }
};

}  // namespace ovicut::sim
