// ovicut sim (spec interfaces.md): the whole cell on simulated hardware.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <memory>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "app/cli/commands.hpp"
#include "app/runtime/memory_lock.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/simulation/cycle_timing.hpp"
#include "app/simulation/sim_cell.hpp"
#include "algo/calib/so3.hpp"
#include "app/support/atomic_file.hpp"
#include "app/calibration/calib_json.hpp"
#include "app/hmi/hmi_session.hpp"

namespace ovicut::cli {
using namespace ovicut::simulation;  // the simulated cell is this command's subject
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

// What the calibration mode of `--calibrate` gave, for the summary and the report.
struct CalibSummary {
  bool ran = false, ok = false;
  app::CalibRunResult result;
  std::string file, error;
  double err_X_deg = 0, err_X_mm = 0, err_Y_deg = 0, err_Y_mm = 0;  // against the simulator's truth
  std::uint64_t interlock_violations = 0;
};

double angle_deg(const Mat3& a, const Mat3& b) { return rad2deg(calib::so3_log(a.transpose() * b).norm()); }

// The cell's calibration mode on the simulated cell: an empty hook,
// both robots and the scanner, then calib.json read back and checked as the
// cell checks it before production.
CalibSummary run_calibration_mode(const config::CellConfig& cfg, const SimRunOptions& base) {
  CalibSummary c;
  c.ran = true;
  SimRunOptions ro = base;
  ro.calibrate = true;
  ro.carcasses = 0;
  ro.faults.clear();
  ro.recover_from_journal = false;
  c.file = (base.out_dir.empty() ? std::string(".") : base.out_dir) + "/calib.json";
  ro.calibration_file = c.file;
  SimCell sim(cfg, ro);
  const SimRunResult r = sim.run();
  c.interlock_violations = r.interlock_violations;
  const app::Cell& cell = sim.cell();
  if (cell.calibrations_done() == 0) {
    const auto& f = cell.calibration_run().failure();
    c.error = std::string("calibration mode failed (") + (f.text != nullptr ? f.text : "") + "), end state " +
              r.end_state + ", alarms:";
    for (std::size_t k = 0; k < cell.alarms().size(); ++k)
      c.error += std::string(" ") + app::to_string(cell.alarms()[k].code);
    return c;
  }
  c.result = cell.calibration_run().result();
  auto file = app::read_calib_json(c.file);
  if (!file) {
    c.error = file.error().what;
    return c;
  }
  if (auto v = app::check_validity(*file, cfg.calibration, std::chrono::system_clock::now()); !v) {
    c.error = c.file + ": " + v.error();
    return c;
  }
  c.err_X_deg = angle_deg(file->X.R, cfg.sim.true_X.R);
  c.err_X_mm = (file->X.t - cfg.sim.true_X.t).norm();
  c.err_Y_deg = angle_deg(file->Y.R, cfg.sim.true_Y.R);
  c.err_Y_mm = (file->Y.t - cfg.sim.true_Y.t).norm();
  c.result.X = file->X;
  c.result.Y = file->Y;
  c.ok = r.interlock_violations == 0;
  if (!c.ok) c.error = "interlock violations during calibration";
  return c;
}

void print_calibration(const CalibSummary& c) {
  if (!c.ok) {
    std::printf("ovicut sim --calibrate: %s\n", c.error.c_str());
    return;
  }
  const auto& r = c.result;
  std::printf(
      "ovicut sim --calibrate: calibration mode: %zu samples, %zu used, %zu outliers; rms residual %.4f deg, "
      "%.4f mm; solved in %lld us; wrote %s\n",
      r.samples_total, r.samples_used, r.outliers, r.rms_rot_deg, r.rms_mm, static_cast<long long>(r.solve_time_us),
      c.file.c_str());
  std::printf("  against the simulator's truth: X %.4f deg, %.3f mm; Y %.4f deg, %.3f mm; interlock violations %llu\n",
              c.err_X_deg, c.err_X_mm, c.err_Y_deg, c.err_Y_mm,
              static_cast<unsigned long long>(c.interlock_violations));
}

std::string report_json(const SimRunResult& r, const CalibSummary& cal, const CycleTiming* timing = nullptr) {
  nlohmann::json j;
  if (cal.ran) {
    j["calibration"] = {
        {"ok", cal.ok},
        {"file", cal.file},
        {"samples", cal.result.samples_total},
        {"samples_used", cal.result.samples_used},
        {"outliers", cal.result.outliers},
        {"residual_rms", {{"rotation_deg", cal.result.rms_rot_deg}, {"translation_mm", cal.result.rms_mm}}},
        {"interlock_violations", cal.interlock_violations}};
    if (!cal.ok) j["calibration"]["error"] = cal.error;
  }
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
  // What the plant monitor judged (spec cell.md's rules), and what it could not see.
  nlohmann::json by_rule = nlohmann::json::object();
  for (std::size_t i = 0; i < sim::kPlantRuleCount; ++i) by_rule[sim::kPlantRuleNames[i]] = r.violations_by_rule[i];
  j["interlock_monitoring"] = {{"complete", r.coverage.complete()},
                               {"violations_by_rule", by_rule},
                               {"not_monitored", r.coverage.list(sim::Watched::Not)},
                               {"partly_monitored", r.coverage.list(sim::Watched::Partly)},
                               {"why", r.coverage.why}};
  // Where each carcass's time went (phases) and the carcasses per hour.
  if (timing != nullptr) j["cycle_timing"] = timing->report();
  j["end_state"] = r.end_state;
  j["sim_time_s"] = r.sim_seconds;
  j["wall_time_s"] = r.wall_seconds;
  return j.dump(2) + "\n";
}

std::atomic<bool> g_sim_stop{false};
void on_sim_signal(int) { g_sim_stop.store(true); }

std::unique_ptr<hmi::HmiSession> start_sim_hmi(const config::CellConfig& cfg, const SimOptions& o, SimRunOptions& ro) {
  if (o.hmi.empty()) return nullptr;
  std::string err;
  auto s = hmi::HmiSession::start_for_sim(cfg, o.hmi, o.out_dir, &err);
  if (!s) throw EnvironmentError("ovicut sim: hmi: " + err);
  std::fprintf(stderr, "ovicut sim: %s\n", s->banner().c_str());
  ro.realtime = true;
  ro.external_operator = true;
  ro.stop = &g_sim_stop;
  ro.on_step = [h = s.get()](SimCell& sc) { h->on_cycle(sc.cell(), sc.journal(), sc.now()); };
  struct sigaction sa {};
  sa.sa_handler = on_sim_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return s;
}

}  // namespace

int run_sim(const config::CellConfig& cfg, const SimOptions& o) {
  if (o.fault == "list") {
    for (const auto& n : sim_fault_names())
      std::cout << n << "  (injected in " << app::to_string(default_fault_phase(n)) << ")\n";
    return kExitOk;
  }
  // Before anything is reserved: memory resident from the start, the same
  // from carcass to carcass (app/runtime/memory_lock.hpp).
  if (auto m = app::lock_process_memory(); !m)
    std::fprintf(stderr, "ovicut sim: memory not locked: %s\n", m.error().c_str());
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
  // --calibrate: the cell's calibration mode first, then production with its result.
  CalibSummary calib;
  if (o.calibrate) {
    if (!ro.out_dir.empty()) std::filesystem::create_directories(ro.out_dir);
    calib = run_calibration_mode(cfg, ro);
    print_calibration(calib);
    std::fflush(stdout);
    if (!calib.ok) {
      std::fprintf(stderr, "ovicut sim: --calibrate: %s\n", calib.error.c_str());
      if (!o.report.empty()) {
        if (auto w = app::write_file_atomically(o.report, report_json(SimRunResult{}, calib)); !w)
          throw EnvironmentError("ovicut sim: " + w.error().what);
      }
      return kExitFailed;
    }
    ro.calibration = SimRunOptions::Calibration{calib.result.X, calib.result.Y};
  }
  // --hmi: the web page is the operator; the run lasts until SIGINT/SIGTERM.
  auto hmi = start_sim_hmi(cfg, o, ro);
  // The phase times and the timeline, sampled after every step.
  CycleTiming timing;
  ro.on_step = [&timing, inner = ro.on_step](SimCell& sc) {
    if (inner) inner(sc);
    timing.sample(sc);
  };
  SimCell sim(cfg, ro);
  const SimRunResult r = sim.run();
  timing.finish(hal::ns_to_s(sim.now()));
  if (hmi) hmi->stop();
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
  // A rule the plant monitor could not see is said so, never counted as 0.
  const std::string violations =
      r.coverage.complete()
          ? "interlock violations " + std::to_string(r.interlock_violations)
          : "interlock violations " + std::to_string(r.interlock_violations) +
                " in the rules monitored; NOT monitored: " + r.coverage.list(sim::Watched::Not) +
                ", in part only: " + r.coverage.list(sim::Watched::Partly) + " (" + r.coverage.why + ")";
  std::printf(
      "ovicut sim: %zu carcass(es), %d completed, %zu aborted; cycle time mean %.1f s, max %.1f s; "
      "%.1f s simulated in %.1f s; %s; end state %s\n",
      r.carcasses.size(), done, r.carcasses.size() - static_cast<std::size_t>(done), done ? sum / done : 0.0, mx,
      r.sim_seconds, r.wall_seconds, violations.c_str(), r.end_state.c_str());
  for (const auto& [code, n] : alarm_counts) std::printf("  alarm %s x%d\n", code.c_str(), n);
  for (const auto& v : r.violations) std::printf("  violation %s\n", v.c_str());
  std::printf("%s", timing.summary().c_str());
  std::printf("  plans, calib.json and the journal are in %s/\n", o.out_dir.c_str());
  if (!o.report.empty()) {
    if (auto w = app::write_file_atomically(o.report, report_json(r, calib, &timing)); !w)
      throw EnvironmentError("ovicut sim: " + w.error().what);
  }
  if (!o.timeline.empty()) {
    const std::string svg = timing.timeline_svg();
    if (svg.empty()) throw EnvironmentError("ovicut sim: --timeline: no carcass cycle to draw");
    if (auto w = app::write_file_atomically(o.timeline, svg); !w)
      throw EnvironmentError("ovicut sim: " + w.error().what);
  }
  return r.ok ? kExitOk : kExitFailed;
}

}  // namespace ovicut::cli
