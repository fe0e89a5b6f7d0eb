#pragma once
// Shared set-up of the hardware-in-the-loop tests: the shipped simulator
// configuration, a scratch folder, and the journal read back.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/simulation/sim_cell.hpp"
#include "app/journal/journal_reader.hpp"
#include "config/loader.hpp"

namespace ovicut::test {

inline std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ovicut-hil-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The process's peak resident set (VmHWM) in kB, or -1.
inline long vm_hwm_kb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f) != nullptr)
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) break;
  std::fclose(f);
  return kb;
}

inline std::vector<app::JournalRecord> read_records(const std::string& path, std::size_t* skipped = nullptr) {
  std::vector<app::JournalRecord> out;
  auto r = app::for_each_journal_record(path, [&](const app::JournalRecord& rec, std::size_t) { out.push_back(rec); });
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().what);
  if (r && skipped != nullptr) *skipped = r->skipped;
  return out;
}

// Every CarcassStart has its CarcassEnd, phases in between belong to it.
inline void expect_complete_journal(const std::vector<app::JournalRecord>& recs) {
  std::uint32_t open = 0;
  int starts = 0, ends = 0;
  for (const auto& r : recs) {
    if (r.type == app::RecordType::CarcassStart) {
      EXPECT_EQ(open, 0u) << "a carcass started before the last one ended";
      open = r.carcass_id;
      ++starts;
    } else if (r.type == app::RecordType::CarcassEnd) {
      EXPECT_EQ(r.carcass_id, open);
      open = 0;
      ++ends;
    }
  }
  EXPECT_EQ(starts, ends);
  EXPECT_EQ(open, 0u) << "the journal ends with a carcass still open";
}

}  // namespace ovicut::test
