// `ovicut ctl` and `ovicut status` against a real server and a real status file.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/control/control_server.hpp"
#include "app/status/status_file_writer.hpp"
#include "temp_dir.hpp"

using namespace ovicut;
using ovicut::test::TempDir;
using namespace std::chrono_literals;

namespace {
config::CellConfig cfg_in(const TempDir& d) {
  config::CellConfig c;
  c.paths.control_socket = d.file("ctl.sock");
  c.paths.status = d.file("ovicut.status");
  return c;
}

// Captures std::cout / std::cerr for the scope.
class Capture {
 public:
  Capture() : out_(std::cout.rdbuf(o_.rdbuf())), err_(std::cerr.rdbuf(e_.rdbuf())) {}
  ~Capture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  std::string out() const { return o_.str(); }
  std::string err() const { return e_.str(); }

 private:
  std::ostringstream o_, e_;
  std::streambuf* out_;
  std::streambuf* err_;
};
}  // namespace

TEST(CtlCommand, NoControllerIsExitFourWithOneLine) {
  TempDir d;
  Capture cap;
  EXPECT_EQ(cli::run_ctl(cfg_in(d), cli::CtlOptions{"Start"}), cli::kExitEnvironment);
  EXPECT_EQ(cap.err(), "ovicut ctl: no controller running (nothing listens on " + d.file("ctl.sock") + ")\n");
}

TEST(CtlCommand, UnknownCommandIsBadInput) {
  TempDir d;
  EXPECT_THROW(cli::run_ctl(cfg_in(d), cli::CtlOptions{"Jump"}), cli::InputError);
}

TEST(CtlCommand, AcceptedAndRefusedVerdicts) {
  TempDir d;
  const auto cfg = cfg_in(d);
  app::ControlServer s(cfg.paths.control_socket);
  std::string err;
  ASSERT_TRUE(s.start(&err)) << err;
  std::atomic<bool> stop{false};
  std::thread cycle([&] {
    while (!stop) {
      app::ControlRequest r;
      while (s.poll(r)) s.reply(r.id, r.command != app::ControlCommand::Start, "E-stop chain not healthy");
      std::this_thread::sleep_for(1ms);
    }
  });
  {
    Capture cap;
    EXPECT_EQ(cli::run_ctl(cfg, cli::CtlOptions{"reset"}), cli::kExitOk);
    EXPECT_EQ(cap.out(), "Reset: accepted: E-stop chain not healthy\n");
  }
  {
    Capture cap;
    EXPECT_EQ(cli::run_ctl(cfg, cli::CtlOptions{"Start"}), cli::kExitFailed);
    EXPECT_EQ(cap.err(), "ovicut ctl: Start refused: E-stop chain not healthy\n");
  }
  stop = true;
  cycle.join();
}

TEST(StatusCommand, NoStatusFileIsExitFour) {
  TempDir d;
  Capture cap;
  EXPECT_EQ(cli::run_status(cfg_in(d), cli::StatusOptions{}), cli::kExitEnvironment);
  EXPECT_NE(cap.err().find("no controller running"), std::string::npos) << cap.err();
}

TEST(StatusCommand, PrintsTheLiveStatusAndRefusesAStaleOne) {
  TempDir d;
  const auto cfg = cfg_in(d);
  app::StatusPublisher pub;
  app::StatusSnapshot s;
  s.set_state("Execute");
  s.set_mode("production");
  s.set_phase("cut");
  s.carcass_id = 31;
  pub.publish(s);
  app::StatusFileWriter w(pub, cfg.paths.status, 50ms);
  std::string err;
  ASSERT_TRUE(w.start(&err)) << err;
  for (int i = 0; i < 2000 && w.writes() == 0; ++i) std::this_thread::sleep_for(1ms);
  {
    Capture cap;
    EXPECT_EQ(cli::run_status(cfg, cli::StatusOptions{}), cli::kExitOk) << cap.err();
    EXPECT_NE(cap.out().find("state:      Execute (production)"), std::string::npos) << cap.out();
    EXPECT_NE(cap.out().find("carcass:    31"), std::string::npos) << cap.out();
  }
  w.stop();
  // A file written long ago (an old controller's) says nobody is running.
  std::ifstream in(cfg.paths.status);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("\"written_at\":\"") + 14;
  text.replace(at, 4, "2001");
  std::ofstream(cfg.paths.status, std::ios::trunc) << text;
  Capture cap;
  EXPECT_EQ(cli::run_status(cfg, cli::StatusOptions{}), cli::kExitEnvironment);
  EXPECT_NE(cap.err().find("no controller running"), std::string::npos) << cap.err();
}
