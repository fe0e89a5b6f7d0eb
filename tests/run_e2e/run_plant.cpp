#include "run_plant.hpp"

#include <chrono>
#include <stdexcept>

namespace ovicut::test {

namespace {
sim::RobotSimConfig scaled(sim::RobotSimConfig c, double speed_scale) {
  c.speed_scale = speed_scale;
  return c;
}
// Real time over loopback sockets: the link's latency is the controller's
// scheduling and the Modbus poll, not one simulated period.
sim::PlantMonitorOptions monitor_options(const config::CellConfig& cfg) {
  sim::PlantMonitorOptions o;
  o.min_clamp_kpa = cfg.valve_terminal.min_clamp_pressure_kpa;
  o.min_supply_kpa = cfg.valve_terminal.min_supply_pressure_kpa;
  o.scans_per_carcass = static_cast<int>(cfg.scan.poses.size());
  o.bounds = sim::ReactionBounds::from_config(cfg);
  o.bounds.link_latency = hal::ms_to_ns(50);
  return o;
}
}  // namespace

RunPlant::RunPlant(const config::CellConfig& cfg, double speed_scale, std::uint64_t carcass_seed)
    : cfg_(cfg),
      scanner_(cfg.scanner, cfg.sim),
      carcass_(sim::CarcassModel::random(carcass_seed)),
      monitor_(monitor_options(cfg)) {
  vt_ = std::make_unique<sim::ValveTerminalServer>(cfg.valve_terminal.map);  // real time
  scan_robot_ =
      std::make_unique<sim::RobotSimulator>(scaled(sim::RobotSimConfig::scanning(cfg), speed_scale), scan_bus_);
  cut_robot_ = std::make_unique<sim::RobotSimulator>(scaled(sim::RobotSimConfig::cutting(cfg), speed_scale), cut_bus_);
  bridge_.set_cloud_source([this](std::uint32_t, std::vector<cloud::Point>& out) { render(out); });
}

RunPlant::~RunPlant() { stop(); }

void RunPlant::start() {
  if (!vt_->start()) throw std::runtime_error("plant: cannot start the valve-terminal simulator on 127.0.0.1");
  // Ephemeral ports; each robot answers whoever sends to it first (the controller).
  if (!scan_bus_.open("127.0.0.1:0", "127.0.0.1:0") || !cut_bus_.open("127.0.0.1:0", "127.0.0.1:0"))
    throw std::runtime_error("plant: cannot open the robots' UDP links on 127.0.0.1");
  if (!bridge_.start()) throw std::runtime_error("plant: cannot start the scanner bridge on 127.0.0.1");
  vt_->with_model([](sim::ValveTerminalModel& m) {
    m.set_carcass_present(true);
    return 0;
  });
  thread_ = std::thread([this] { run(); });
}

void RunPlant::start_camera(const std::string& serial) {
  auto o = sim::camera_options_for(cfg_.scanner, cfg_.sim);
  o.serial = serial;
  // The camera learns the scanner's pose as the bridge does: render() reads
  // the scanning robot simulator's true flange when the frame is sent.
  camera_ = std::make_unique<sim::GenicamCameraSim>(
      o, [this](std::uint64_t, std::vector<cloud::Point>& out) { render(out); });
  std::string err;
  if (!camera_->start(&err)) throw std::runtime_error("plant: " + err);
}

void RunPlant::stop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
  if (camera_) camera_->stop();
  bridge_.stop();
  vt_->stop();
  scan_bus_.close();
  cut_bus_.close();
}

PlantSnapshot RunPlant::snapshot() {
  std::lock_guard<std::mutex> lock(mu_);
  PlantSnapshot s = snap_;
  s.violations = monitor_.violations();
  s.messages = monitor_.messages();
  s.scans_served = bridge_.requests();
  return s;
}

void RunPlant::run() {
  // Bounded by quit_: stop() ends it within one millisecond step.
  auto next = std::chrono::steady_clock::now();
  while (!quit_.load()) {
    step(clock_.now());
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
}

void RunPlant::step(hal::Nanos now) {
  std::lock_guard<std::mutex> lock(mu_);
  scan_robot_->step(now);
  cut_robot_->step(now);
  const auto& map = cfg_.valve_terminal.map;
  vt_->with_model([&](sim::ValveTerminalModel& m) {
    monitor_.step(now, sim::PlantView{&m, scan_robot_.get(), cut_robot_.get(), nullptr});
    const bool cutter = m.coil(map.cutter_on);
    if (cutter && !snap_.cutter_on) ++snap_.cutter_starts;
    snap_.cutter_on = cutter;
    snap_.clamp1 = m.position(0);
    snap_.clamp2 = m.position(1);
    // The line takes the carcass on once both clamps have opened after holding it.
    const bool clamped = m.position(0) > 0.99 && m.position(1) > 0.99;
    const bool open = m.position(0) < 0.01 && m.position(1) < 0.01;
    if (clamped) was_clamped_ = true;
    if (was_clamped_ && open && carcass_on_hook_) {
      if (opened_at_ < 0) opened_at_ = now;
      if (now - opened_at_ > hal::ms_to_ns(300)) {
        m.set_carcass_present(false);
        carcass_on_hook_ = false;
        ++snap_.carcasses_released;
      }
    }
    return 0;
  });
  snap_.scan_moving = scan_robot_->moving();
  snap_.cut_moving = cut_robot_->moving();
  snap_.links_alive = scan_robot_->controller_alive() && cut_robot_->controller_alive();
}

void RunPlant::render(std::vector<cloud::Point>& out) {
  // Where the scanner really is: {O2} -> {S} = Y^-1 A X with the true X, Y.
  Pose T_O2_S;
  bool on_hook = false;
  std::uint64_t seed = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    T_O2_S = cfg_.sim.true_Y.inverse() * scan_robot_->flange() * cfg_.sim.true_X;
    on_hook = carcass_on_hook_;
    seed = render_seed_++;
  }
  if (!on_hook) return;
  cloud::PointCloud cloud(static_cast<std::size_t>(cfg_.capacity.max_points_per_scan));
  (void)scanner_.render(carcass_, T_O2_S, cfg_.sim.seed + seed * 7919u, cloud);
  out.assign(cloud.points().begin(), cloud.points().end());
}

}  // namespace ovicut::test
