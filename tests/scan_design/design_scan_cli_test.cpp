// `ovicut design-scan` end to end: bad options exit 2 naming the option and
// write nothing; a small design (one envelope carcass per family) exits 0
// and writes [[scan.poses]] tables the configuration loader accepts, fewer
// than the paper's 25, each reachable.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/loader.hpp"
#include "sim/scanner/scan_pose_design.hpp"

namespace ovicut {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs ovicut with args (stdout and stderr to out_file); the exit status, -1 if killed or timed out.
int run_ovicut(const std::vector<std::string>& args, const std::string& out_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(OVICUT_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(OVICUT_BINARY, argv.data());
    _exit(127);
  }
  int st = 0;
  for (int i = 0; i < 12000; ++i) {  // 120 s at most
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

class DesignScanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ovicut_design_scan_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(DesignScanCli, BadOptionsExit2AndWriteNothing) {
  const std::string out = path("poses.toml"), log = path("log");
  EXPECT_EQ(run_ovicut({"design-scan"}, log), 2);
  EXPECT_NE(slurp(log).find("--out"), std::string::npos) << slurp(log);
  EXPECT_EQ(run_ovicut({"design-scan", "--out", out, "--carcasses-per-family", "0"}, log), 2);
  EXPECT_NE(slurp(log).find("--carcasses-per-family: 0 is outside 1..12"), std::string::npos) << slurp(log);
  EXPECT_EQ(run_ovicut({"design-scan", "--out", out, "--max-spacing-mm", "0.5"}, log), 2);
  EXPECT_NE(slurp(log).find("--max-spacing-mm"), std::string::npos) << slurp(log);
  EXPECT_EQ(run_ovicut({"design-scan", "--out", out, "--landmark-views", "9"}, log), 2);
  EXPECT_NE(slurp(log).find("--landmark-views"), std::string::npos) << slurp(log);
  EXPECT_EQ(run_ovicut({"design-scan", "--out", out, "--max-spacing-mm", "abc"}, log), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DesignScanCli, WritesPosesTheLoaderAccepts) {
  const std::string out = path("poses.toml"), log = path("log");
  ASSERT_EQ(run_ovicut({"design-scan", "--out", out, "--carcasses-per-family", "1"}, log), 0) << slurp(log);
  const std::string toml = slurp(out);
  ASSERT_NE(toml.find("[[scan.poses]]"), std::string::npos) << toml;
  // The shipped simulator configuration with these poses instead of its own.
  std::string cell = slurp(OVICUT_SOURCE_DIR "/config/cell.sim.toml");
  const auto at = cell.find("[[scan.poses]]");
  ASSERT_NE(at, std::string::npos);
  cell = cell.substr(0, at) + toml;
  {
    std::ofstream f(path("cell.toml"));
    f << cell;
  }
  const config::CellConfig cfg = config::load_file(path("cell.toml"));
  EXPECT_GE(cfg.scan.poses.size(), 3u);
  EXPECT_LT(cfg.scan.poses.size(), 25u);
  EXPECT_TRUE(sim::check_scan_poses_reachable(cfg.scan.poses, cfg.scan_robot));
  // Unwritable: exit 4, the old file untouched.
  EXPECT_EQ(run_ovicut({"design-scan", "--out", path("no/such/dir/poses.toml"), "--carcasses-per-family", "1"}, log),
            4);
  EXPECT_NE(slurp(log).find("no/such/dir"), std::string::npos) << slurp(log);
}

}  // namespace
}  // namespace ovicut
