#pragma once
// HmiSession: everything `--hmi` adds to `ovicut run` and `ovicut sim
// --realtime`, started with one call and stopped with one.
//
// - run already has a status publisher and a control socket: the session is
//   the HmiServer reading that publisher and sending to that socket.
// - sim has neither: the session owns them (the status file and the control
//   socket in the output folder, so `ovicut status` and `ovicut ctl` work on
//   the simulated cell too), and on_cycle() is the cycle's side: commands
//   applied and journaled, the snapshot published. With no [hmi] token_file,
//   sim writes a fresh random token to OUT/hmi.token (mode 0600).
#include <cstdint>
#include <memory>
#include <string>

#include "app/cell/cell.hpp"
#include "app/control/control_server.hpp"
#include "app/journal/journal.hpp"
#include "app/status/status_file_writer.hpp"
#include "app/status/status_publisher.hpp"
#include "app/hmi/hmi_server.hpp"
#include "config/cell_config.hpp"

namespace ovicut::hmi {

class HmiSession {
 public:
  // The HMI of `ovicut run`: listen from --hmi (listen_override) or [hmi]
  // listen; nullptr when both are empty. Throws config::ConfigError for a
  // refused address or token file; *error (and nullptr) when it cannot listen.
  static std::unique_ptr<HmiSession> start_for_run(const config::CellConfig& cfg, const std::string& listen_override,
                                                   const app::StatusPublisher& status, std::string* error);
  // The HMI of `ovicut sim --realtime --hmi HOST:PORT` (never from the file
  // alone: parallel simulations would fight over one port).
  static std::unique_ptr<HmiSession> start_for_sim(const config::CellConfig& cfg, const std::string& listen,
                                                   const std::string& out_dir, std::string* error);
  ~HmiSession();
  HmiSession(const HmiSession&) = delete;
  HmiSession& operator=(const HmiSession&) = delete;

  // sim's cycle thread, after each step: no allocation, no system call.
  void on_cycle(app::Cell& cell, app::Journal* journal, hal::Nanos now);
  void stop();

  [[nodiscard]] const HmiServer& server() const { return *server_; }
  // One line for the operator: where the page is and where the token is.
  [[nodiscard]] std::string banner() const;

 private:
  HmiSession() = default;
  std::unique_ptr<app::StatusPublisher> own_status_;
  std::unique_ptr<app::StatusFileWriter> status_file_;
  std::unique_ptr<app::ControlServer> control_;
  std::unique_ptr<HmiServer> server_;
  std::string token_note_;
  app::StatusSnapshot snap_;
  hal::Nanos t0_ = -1;
  std::uint64_t cycles_ = 0;
};

}  // namespace ovicut::hmi
