#pragma once
// The rig of the `ovicut run` end-to-end tests: a cell configuration pointed
// at a RunPlant's ports (written as a TOML file, loaded by the program as an
// operator's file would be), a calib.json of the plant's true geometry, and
// the `ovicut` binary run as a child process and commanded with `ovicut ctl`.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/calibration/calib_json.hpp"
#include "app/status/status_file_reader.hpp"
#include "config/loader.hpp"

namespace ovicut::test {

// Sets KEY's line in [SECTION] of a TOML text (the key must be there).
inline std::string set_key(std::string text, const std::string& section, const std::string& key,
                           const std::string& value) {
  const auto head = text.find("\n[" + section + "]\n");
  if (head == std::string::npos) throw std::runtime_error("no [" + section + "]");
  const auto end = text.find("\n[", head + 1);
  const auto at = text.find("\n" + key + " = ", head);
  if (at == std::string::npos || (end != std::string::npos && at > end))
    throw std::runtime_error("no " + key + " in [" + section + "]");
  const auto eol = text.find('\n', at + 1);
  return text.replace(at + 1, eol - at - 1, key + " = " + value);
}

inline std::string quoted(const std::string& s) { return "\"" + s + "\""; }

struct RunRigPorts {
  std::uint16_t valve_terminal = 0, scan_link = 0, cut_link = 0, scanner = 0;
};

// The link timeouts of these tests. The controller, the plant and the camera
// share a test runner's two cores with other tests, in a sanitizer build too.
// A thread there can wait hundreds of milliseconds for a core, and with the
// shipped 50 ms Modbus timeout and 100 ms staleness one such wait held the
// cell with VALVE_TERMINAL_LOST (a CI run, the GigE Vision case). The cases
// test the transports end to end, not how fast a loss is seen. The drivers'
// own tests check that timing on an injected clock. Both sides of a link get
// the same figures: the plant (with_loaded_runner_timing) and the file
// (run_config_text).
struct LoadedRunnerTiming {
  static constexpr int vt_response_timeout_ms = 1000;
  static constexpr int vt_stale_ms = 2000;
  static constexpr int link_heartbeat_timeout_ms = 2000;
  static constexpr int link_ack_timeout_ms = 1000;
};

inline config::CellConfig with_loaded_runner_timing(config::CellConfig c) {
  c.valve_terminal.response_timeout_ms = LoadedRunnerTiming::vt_response_timeout_ms;
  c.valve_terminal.stale_ms = LoadedRunnerTiming::vt_stale_ms;
  for (auto* l : {&c.scan_link, &c.cut_link}) {
    l->heartbeat_timeout_ms = LoadedRunnerTiming::link_heartbeat_timeout_ms;
    l->ack_timeout_ms = LoadedRunnerTiming::link_ack_timeout_ms;
  }
  return c;
}

// The shipped simulator configuration, pointed at the plant and at dir, with
// short holds and dwells so that one carcass takes seconds, not minutes, and
// the link timeouts above.
inline std::string run_config_text(const std::string& dir, const RunRigPorts& p) {
  std::ifstream in(std::string(OVICUT_SOURCE_DIR) + "/config/cell.sim.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string t = ss.str();
  t = set_key(t, "valve_terminal", "port", std::to_string(p.valve_terminal));
  t = set_key(t, "valve_terminal", "response_timeout_ms", std::to_string(LoadedRunnerTiming::vt_response_timeout_ms));
  t = set_key(t, "valve_terminal", "stale_ms", std::to_string(LoadedRunnerTiming::vt_stale_ms));
  for (const auto& [link, port] : {std::pair{"scan_link", p.scan_link}, std::pair{"cut_link", p.cut_link}}) {
    t = set_key(t, link, "transport", quoted("udp"));
    t = set_key(t, link, "udp_local", quoted("127.0.0.1:0"));
    t = set_key(t, link, "udp_remote", quoted("127.0.0.1:" + std::to_string(port)));
    t = set_key(t, link, "heartbeat_timeout_ms", std::to_string(LoadedRunnerTiming::link_heartbeat_timeout_ms));
    t = set_key(t, link, "ack_timeout_ms", std::to_string(LoadedRunnerTiming::link_ack_timeout_ms));
  }
  t = set_key(t, "scanner", "transport", quoted("tcp"));
  t = set_key(t, "scanner", "address", quoted("127.0.0.1:" + std::to_string(p.scanner)));
  t = set_key(t, "scan", "hold_s", "0.1");
  t = set_key(t, "cutter", "steriliser_dwell_s", "0.5");
  t = set_key(t, "calibration", "file", quoted(dir + "/calib.json"));
  t = set_key(t, "paths", "journal", quoted(dir + "/ovicut.journal"));
  t = set_key(t, "paths", "status", quoted(dir + "/ovicut.status"));
  t = set_key(t, "paths", "control_socket", quoted(dir + "/ovicut.sock"));
  t = set_key(t, "paths", "output_dir", quoted(dir + "/out"));
  // No web page: the cases run in parallel and a fixed port would collide.
  t = set_key(t, "hmi", "listen", quoted(""));
  return t;
}

// calib.json with the plant's true X, Y, Z, dated age_days ago.
inline void write_true_calibration(const config::CellConfig& cfg, const std::string& path, double age_days) {
  app::CalibFile f;
  f.X = cfg.sim.true_X;
  f.Y = cfg.sim.true_Y;
  f.Z = cfg.sim.true_Z;
  f.samples = f.samples_total = 20;
  f.rms_rot_deg = 0.02;
  f.rms_mm = 0.1;
  f.has_rms = true;
  f.date = app::format_iso8601_utc(std::chrono::system_clock::now() -
                                   std::chrono::seconds(static_cast<long long>(age_days * 86400)));
  if (!app::write_calib_json(path, f)) throw std::runtime_error("cannot write " + path);
}

// In a forked child: dies with the test (a test killed by ctest's timeout must
// not leave a controller running), stdout and stderr to the file at path.
// Async-signal-safe only.
inline void redirect_output(const char* path, int mode) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_CLOEXEC | mode, 0644);
  if (fd < 0) return;
  dup2(fd, 1);
  dup2(fd, 2);
}

// Runs `ovicut ARGS...` to its end (bounded by the command's own 1 s
// timeouts); returns the exit status, output to log.
inline int ovicut_exit(const std::vector<std::string>& args, const std::string& log) {
  // Everything the child needs is prepared before fork(): the plant's threads
  // run on, and the child may only call async-signal-safe functions.
  std::vector<char*> argv{const_cast<char*>(OVICUT_BINARY)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    redirect_output(log.c_str(), O_APPEND);
    execv(OVICUT_BINARY, argv.data());
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

class RunProcess {
 public:
  RunProcess(const std::string& config, const std::string& log) {
    pid_ = fork();
    if (pid_ == 0) {
      redirect_output(log.c_str(), O_TRUNC);
      execl(OVICUT_BINARY, OVICUT_BINARY, "run", "--config", config.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~RunProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  RunProcess(const RunProcess&) = delete;
  RunProcess& operator=(const RunProcess&) = delete;

  // Sends sig and waits up to limit for the exit; nullopt if still running.
  std::optional<int> signal_and_wait(int sig, std::chrono::milliseconds limit) {
    kill(pid_, sig);
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
  }
  [[nodiscard]] bool running() {
    if (exited_) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) exited_ = true;
    return !exited_;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
};

// Polls pred every 50 ms until it holds or limit passes.
template <typename Pred>
bool wait_for(Pred pred, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}

inline std::optional<app::StatusSnapshot> read_status(const std::string& path) {
  auto f = app::read_status_file(path);
  if (!f) return std::nullopt;
  return f->snapshot;
}

inline std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The last n lines of a text file (the journal), for a failure's message.
inline std::string file_tail(const std::string& path, std::size_t n) {
  const std::string t = file_text(path);
  std::size_t at = t.size();
  for (std::size_t k = 0; k <= n && at > 0; ++k) {  // the file ends with a newline: n + 1 of them
    const auto nl = t.rfind('\n', at - 1);
    at = nl == std::string::npos ? 0 : nl;
  }
  return t.substr(at);
}

}  // namespace ovicut::test
