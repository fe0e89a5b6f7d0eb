#include "app/hmi/hmi_session.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "app/cell/cell_status.hpp"
#include "app/control/control_dispatch.hpp"
#include "config/loader.hpp"

namespace ovicut::hmi {
namespace {

HmiOptions options_from(const config::CellConfig& cfg, const std::string& listen) {
  HmiOptions o;
  o.listen = listen;
  if (!cfg.hmi.token_file.empty()) o.token = config::read_hmi_token(cfg.hmi.token_file);
  o.control_socket = cfg.paths.control_socket;
  o.plan_dir = cfg.paths.output_dir;
  o.calibration_file = cfg.calibration.file;
  o.calibration = cfg.calibration;
  return o;
}

// 32 hex digits from the kernel's random source, written owner-only.
std::string write_fresh_token(const std::string& path) {
  std::random_device rd;
  char tok[33];
  for (int i = 0; i < 32; ++i) tok[i] = "0123456789abcdef"[rd() & 15U];
  tok[32] = '\0';
  ::unlink(path.c_str());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw config::ConfigError(path + ": cannot create the HMI's token file");
  const std::string line = std::string(tok) + "\n";
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!ok) throw config::ConfigError(path + ": cannot write the HMI's token file");
  return tok;
}

}  // namespace

std::unique_ptr<HmiSession> HmiSession::start_for_run(const config::CellConfig& cfg, const std::string& listen_override,
                                                      const app::StatusPublisher& status, std::string* error) {
  config::HmiConfig h = cfg.hmi;
  if (!listen_override.empty()) {
    h.listen = listen_override;
    config::check_hmi_listen(h, "--hmi");
  }
  if (h.listen.empty()) return nullptr;
  std::unique_ptr<HmiSession> s(new HmiSession());
  HmiOptions o = options_from(cfg, h.listen);
  s->token_note_ = o.token.empty() ? "read-only: no [hmi] token_file" : "commands need the token of " + h.token_file;
  s->server_ = std::make_unique<HmiServer>(std::move(o), status);
  if (!s->server_->start(error)) return nullptr;
  return s;
}

std::unique_ptr<HmiSession> HmiSession::start_for_sim(const config::CellConfig& cfg, const std::string& listen,
                                                      const std::string& out_dir, std::string* error) {
  config::HmiConfig h = cfg.hmi;
  h.listen = listen;
  config::check_hmi_listen(h, "--hmi");
  if (listen.empty()) return nullptr;
  const std::string dir = out_dir.empty() ? "." : out_dir;
  std::filesystem::create_directories(dir);
  std::unique_ptr<HmiSession> s(new HmiSession());
  s->own_status_ = std::make_unique<app::StatusPublisher>();
  config::CellConfig c = cfg;
  c.paths.control_socket = dir + "/ovicut.sock";
  c.paths.status = dir + "/ovicut.status";
  c.paths.output_dir = dir;
  c.calibration.file = dir + "/calib.json";
  HmiOptions o = options_from(c, listen);
  if (o.token.empty()) {
    o.token = write_fresh_token(dir + "/hmi.token");
    s->token_note_ = "commands need the token in " + dir + "/hmi.token";
  } else {
    s->token_note_ = "commands need the token of " + h.token_file;
  }
  s->status_file_ = std::make_unique<app::StatusFileWriter>(*s->own_status_, c.paths.status);
  s->control_ = std::make_unique<app::ControlServer>(c.paths.control_socket, s->own_status_.get());
  if (!s->status_file_->start(error) || !s->control_->start(error)) return nullptr;
  s->server_ = std::make_unique<HmiServer>(std::move(o), *s->own_status_);
  if (!s->server_->start(error)) return nullptr;
  return s;
}

HmiSession::~HmiSession() { stop(); }

void HmiSession::stop() {
  if (server_) server_->stop();
  if (control_) control_->stop();
  if (status_file_) status_file_->stop();
}

void HmiSession::on_cycle(app::Cell& cell, app::Journal* journal, hal::Nanos now) {
  if (control_ == nullptr) return;
  if (t0_ < 0) t0_ = now;
  app::ControlRequest req;
  while (control_->poll(req)) {
    const char* why = "";
    const bool ok = app::apply_control_request(cell, journal, req, now, &why);
    control_->reply(req.id, ok, why);
  }
  if (cycles_++ % 25 == 0) {  // 10 times a second at a 4 ms period
    app::fill_status(cell, cell.calibrating() ? "calibration" : "production", hal::ns_to_s(now - t0_), snap_);
    own_status_->publish(snap_);
  }
}

std::string HmiSession::banner() const { return "HMI on " + server_->url() + " (" + token_note_ + ")"; }

}  // namespace ovicut::hmi
