// `ovicut calibrate` end to end: simulated sample file -> run_calibrate ->
// calib.json parsed and checked against the known X, Y, Z.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/calibration/calib_json.hpp"
#include "sim/calib/calib_samples.hpp"
#include "sim/calib/sample_file_writer.hpp"

namespace ovicut::cli {
namespace {

namespace fs = std::filesystem;

struct TmpDir {
  fs::path p = fs::temp_directory_path() / ("ovicut_calib_cli_" + std::to_string(::getpid()));
  TmpDir() { fs::create_directories(p); }
  ~TmpDir() { fs::remove_all(p); }
  std::string operator/(const std::string& f) const { return (p / f).string(); }
};

std::unique_ptr<sim::CalibSimSet> sim_file(const std::string& path, std::size_t n, double out, std::uint64_t seed) {
  auto set = std::make_unique<sim::CalibSimSet>();
  sim::CalibSimOptions o;
  o.samples = n;
  o.noise_rot_deg = 0.05;
  o.noise_mm = 0.1;
  o.outlier_fraction = out;
  o.seed = seed;
  EXPECT_TRUE(sim::generate_calib_samples(sim::random_cell(seed, 5, 20), o, *set));
  EXPECT_EQ(sim::write_sample_file(path, set->measured.span(), "simulated\nseed " + std::to_string(seed)), "");
  return set;
}

double rot_deg(const Pose& a, const Pose& b) { return rad2deg(Eigen::AngleAxisd(a.R.transpose() * b.R).angle()); }

TEST(CalibCli, EndToEndRobustWithOutliersAndSvg) {
  TmpDir d;
  auto set = sim_file(d / "samples.csv", 40, 0.1, 3);
  CalibrateOptions o;
  o.samples = d / "samples.csv";
  o.out = d / "calib.json";
  o.svg = d / "residuals.svg";
  ASSERT_EQ(run_calibrate(config::CellConfig{}, o), kExitOk);
  auto c = app::read_calib_json(o.out);
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->method, "robust");
  EXPECT_LT(rot_deg(c->X, set->truth.X), 0.1);
  EXPECT_LT(rot_deg(c->Y, set->truth.Y), 0.1);
  EXPECT_LT((c->Y.t - set->truth.Y.t).norm(), 3.0);
  EXPECT_LT((c->Z.t - set->truth.Z.t).norm(), 3.0);
  std::vector<int> planted;
  for (int i = 0; i < 40; ++i)
    if (set->outlier[static_cast<std::size_t>(i)]) planted.push_back(i);
  EXPECT_EQ(c->outliers, planted);
  EXPECT_EQ(c->samples, 36);
  EXPECT_TRUE(app::parse_iso8601_utc(c->date).has_value());
  EXPECT_TRUE(app::check_validity(*c, config::CalibrationConfig{}, std::chrono::system_clock::now()));
  EXPECT_GT(c->std_Y.trans_mm(0), 0);
  std::ifstream svg(o.svg);
  std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("class=\"outlier\""), std::string::npos);
}

TEST(CalibCli, EndToEndPaperBothInits) {
  TmpDir d;
  auto set = sim_file(d / "s.csv", 30, 0.0, 4);
  for (const char* init : {"closed-form", "identity"}) {
    CalibrateOptions o;
    o.samples = d / "s.csv";
    o.out = d / "c.json";
    o.method = "paper";
    o.init = init;
    ASSERT_EQ(run_calibrate(config::CellConfig{}, o), kExitOk) << init;
    auto c = app::read_calib_json(o.out);
    ASSERT_TRUE(c) << c.error();
    EXPECT_EQ(c->method, "paper");
    ASSERT_TRUE(c->converged.has_value());
    ASSERT_TRUE(c->iterations.has_value());
    ASSERT_TRUE(c->gradient_norm.has_value());
    if (std::string(init) == "closed-form") {
      EXPECT_TRUE(*c->converged);
      EXPECT_LT(rot_deg(c->X, set->truth.X), 0.2);
    }
  }
}

TEST(CalibCli, RefusesBadInputWithFileAndLine) {
  TmpDir d;
  sim_file(d / "s.csv", 12, 0.0, 5);
  {
    std::ofstream f(d / "s.csv", std::ios::app);
    f << "1,2,3\n";
  }
  CalibrateOptions o;
  o.samples = d / "s.csv";
  o.out = d / "c.json";
  try {
    run_calibrate(config::CellConfig{}, o);
    FAIL() << "not refused";
  } catch (const InputError& e) {
    // 2 comment lines + 12 samples: the bad line is line 15.
    EXPECT_EQ(std::string(e.what()).rfind(o.samples + ":15: expected 48", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
  o.method = "fancy";
  EXPECT_THROW(run_calibrate(config::CellConfig{}, o), InputError);
  o.method = "robust";
  o.noise_mm = -1;
  EXPECT_THROW(run_calibrate(config::CellConfig{}, o), InputError);
}

TEST(CalibCli, DegenerateSetFailsWithoutWriting) {
  TmpDir d;
  // Every sample the same: nothing is determined.
  auto set = std::make_unique<sim::CalibSimSet>();
  sim::CalibSimOptions so;
  so.samples = 1;
  ASSERT_TRUE(sim::generate_calib_samples(sim::random_cell(1, 5, 5), so, *set));
  calib::SampleSet same;
  for (int i = 0; i < 12; ++i) same.push_back(set->exact[0]);
  ASSERT_EQ(sim::write_sample_file(d / "s.csv", same.span(), ""), "");
  CalibrateOptions o;
  o.samples = d / "s.csv";
  o.out = d / "c.json";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_calibrate(config::CellConfig{}, o), kExitFailed);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("degenerate"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(o.out));
}

}  // namespace
}  // namespace ovicut::cli
