// ovicut sim (spec interfaces.md): the whole cell on simulated hardware.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/cli/sim_cell/sim_cell.hpp"
#include "app/core/calib_files/atomic_file.hpp"

namespace ovicut::cli {
namespace {

SimFault parse_fault(const std::string& arg) {
  SimFault f;
  const auto at = arg.find('@');
  f.name = arg.substr(0, at);
  if (!is_sim_fault(f.name)) {
    std::string list;
    for (const auto& n : sim_fault_names()) list += " " + n;
    throw InputError("ovicut sim: --fault: unknown fault \"" + f.name + "\" (expected one of:" + list + ")");
  }
  f.phase = default_fault_phase(f.name);
  if (at != std::string::npos) {
    const std::string ph = arg.substr(at + 1);
    bool found = false;
    for (int i = 0; i < app::kPhaseCount; ++i) {
      if (ph == app::to_string(static_cast<app::Phase>(i))) {
        f.phase = static_cast<app::Phase>(i);
        found = true;
      }
    }
    if (!found)
      throw InputError("ovicut sim: --fault: unknown phase \"" + ph + "\" (expected e.g. scan_move, cut_run)");
  }
  return f;
}

std::string report_json(const SimRunResult& r) {
  nlohmann::json j;
  j["carcasses"] = nlohmann::json::array();
  for (const auto& c : r.carcasses) {
    nlohmann::json a = nlohmann::json::array();
    for (int k = 0; k < c.alarm_count; ++k) a.push_back(app::to_string(c.alarms[static_cast<std::size_t>(k)]));
    j["carcasses"].push_back({{"id", c.id},
                              {"result", c.completed ? "completed" : "aborted"},
                              {"cuts_done", c.cuts_done},
                              {"alarms", a},
                              {"cycle_time_s", c.cycle_time_s}});
  }
  j["interlock_violations"] = r.interlock_violations;
  j["end_state"] = r.end_state;
  j["sim_time_s"] = r.sim_seconds;
  j["wall_time_s"] = r.wall_seconds;
  return j.dump(2) + "\n";
}

}  // namespace

int run_sim(const config::CellConfig& cfg, const SimOptions& o) {
  if (o.fault == "list") {
    for (const auto& n : sim_fault_names())
      std::cout << n << "  (injected in " << app::to_string(default_fault_phase(n)) << ")\n";
    return kExitOk;
  }
  if (o.calibrate) {
    // The simulator always calibrates from the calibration generator; the
    // cell's own calibration mode (C1) is not built yet (issue 6).
    std::cerr << "ovicut sim: --calibrate: the cell's calibration mode is not implemented yet (issue 6); "
                 "without it ovicut sim calibrates from the calibration generator\n";
    return kExitNotImplemented;
  }
  SimRunOptions ro;
  ro.carcasses = static_cast<std::uint32_t>(o.carcasses);
  if (!o.fault.empty()) ro.faults.push_back(parse_fault(o.fault));
  ro.realtime = o.realtime;
  ro.out_dir = o.out_dir;
  ro.journal = o.out_dir + "/ovicut.journal";
  ro.recover_from_journal = true;
  ro.progress = true;
  if (!o.valve_terminal.empty()) {
    const auto colon = o.valve_terminal.rfind(':');
    if (colon == std::string::npos)
      throw InputError("ovicut sim: --valve-terminal: expected HOST:PORT, got \"" + o.valve_terminal + "\"");
    ro.valve_terminal = SimValveTerminal::External;
    ro.external_host = o.valve_terminal.substr(0, colon);
    ro.external_port = std::stoi(o.valve_terminal.substr(colon + 1));
    ro.realtime = true;
  }
  SimCell sim(cfg, ro);
  const SimRunResult r = sim.run();
  // Summary.
  std::map<std::string, int> alarm_counts;
  double sum = 0, mx = 0;
  int done = 0;
  for (const auto& c : r.carcasses) {
    for (int k = 0; k < c.alarm_count; ++k) ++alarm_counts[app::to_string(c.alarms[static_cast<std::size_t>(k)])];
    if (c.completed) {
      sum += c.cycle_time_s;
      mx = std::max(mx, c.cycle_time_s);
      ++done;
    }
  }
  std::printf(
      "ovicut sim: %zu carcass(es), %d completed, %zu aborted; cycle time mean %.1f s, max %.1f s; "
      "%.1f s simulated in %.1f s; interlock violations %llu; end state %s\n",
      r.carcasses.size(), done, r.carcasses.size() - static_cast<std::size_t>(done), done ? sum / done : 0.0, mx,
      r.sim_seconds, r.wall_seconds, static_cast<unsigned long long>(r.interlock_violations), r.end_state.c_str());
  for (const auto& [code, n] : alarm_counts) std::printf("  alarm %s x%d\n", code.c_str(), n);
  for (const auto& v : r.violations) std::printf("  violation %s\n", v.c_str());
  std::printf("  plans, calib.json and the journal are in %s/\n", o.out_dir.c_str());
  if (!o.report.empty()) {
    if (auto w = app::write_file_atomically(o.report, report_json(r)); !w)
      throw EnvironmentError("ovicut sim: " + w.error());
  }
  return r.ok ? kExitOk : kExitFailed;
}

}  // namespace ovicut::cli
