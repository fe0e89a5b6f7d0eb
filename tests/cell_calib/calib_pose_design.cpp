// cell_calib_pose_design: prints the calibration pose pairs of
// config/cell.sim.toml ([calibration] scan_robot_poses_deg / cut_robot_poses_deg),
// designed on the nominal cell (CELL_GEOMETRY: X 120 mm along +z, Y = Rz(180)
// at (2700, 0, 0), Z 150 mm along +z), as docs/calibration.md describes:
// the target in {O2} near x 1400, y +-200, z 750..1350, its normal within
// 30 deg of +x and rolled +-120 deg; the scanner 560..720 mm from it on a
// 30-deg cone around the normal, looking at its centre, rolled +-60 deg; both
// arms' joints (nearest to their park joints) at least 5 deg inside every
// limit, axis 1 within +-60 deg and axis 3 above -100 deg (facing the other
// robot, elbow up), and axis 5 at least 15 deg away from the wrist singularity.
// Not a test: run it by hand when the poses are to be designed again
// (`cell_calib_pose_design [pairs=20] [seed=6] [tilt_deg=30] [cone_deg=30]`;
// it prints the solver's standard deviations for those poses on stderr).
#include <cmath>
#include <exception>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "algo/calib/robust.hpp"
#include "algo/calib/so3.hpp"
#include "algo/kinematics/opw.hpp"
#include "algo/kinematics/robot_models.hpp"
#include "sim/calib/view_geometry.hpp"

using namespace ovicut;
using sim::frame_with_z;
using sim::in_cone;

namespace {

bool inside(const JointLimits& l, const Joints& q, double margin) {
  for (std::size_t i = 0; i < 6; ++i)
    if (q[i] < l.min[i] + margin || q[i] > l.max[i] - margin) return false;
  // Facing the other robot, elbow up: no arm swung round or over backwards.
  if (std::abs(q[0]) > deg2rad(60) || q[2] < deg2rad(-100)) return false;
  return std::abs(q[4]) > deg2rad(15);
}

void print_row(const Joints& q, bool last) {
  std::printf("  [");
  for (std::size_t i = 0; i < 6; ++i) std::printf("%s%.3f", i ? ", " : "", rad2deg(q[i]));
  std::printf("]%s\n", last ? "" : ",");
}

}  // namespace

static int design(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 6;
  const double tilt_deg = argc > 3 ? std::atof(argv[3]) : 30;
  const double cone_deg = argc > 4 ? std::atof(argv[4]) : 30;
  const Pose X{Mat3::Identity(), Vec3(0, 0, 120)};
  const Pose Y{calib::so3_exp(Vec3(0, 0, kPi)), Vec3(2700, 0, 0)};
  const Pose Z{Mat3::Identity(), Vec3(0, 0, 150)};
  const auto sp = kin::irb1600_10_145_parameters();
  const auto sl = kin::irb1600_10_145_limits();
  const auto cp = kin::irb6700_200_260_parameters();
  const auto cl = kin::irb6700_200_260_limits();
  const Joints park{0, deg2rad(-30), deg2rad(30), 0, deg2rad(30), 0};
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Joints> qs, qc;
  for (int attempt = 0; static_cast<int>(qs.size()) < n && attempt < 100000; ++attempt) {
    const Vec3 pT(1400 + 100 * (U(g) - 0.5), 400 * (U(g) - 0.5), 750 + 600 * U(g));
    const Vec3 nT = in_cone(Vec3::UnitX(), deg2rad(tilt_deg), g);
    const Pose T_O2{frame_with_z(nT, deg2rad(240) * (U(g) - 0.5)), pT};
    const auto c = kin::inverse_nearest(cp, cl, T_O2 * Z.inverse(), park);
    if (!c || !inside(cl, c->q, deg2rad(5))) continue;
    const Pose T_O1 = Y * T_O2;
    const Vec3 v = in_cone(T_O1.R.col(2), deg2rad(cone_deg), g);
    const double d = 560 + 160 * U(g);
    const Pose S{frame_with_z(-v, deg2rad(120) * (U(g) - 0.5)), T_O1.t + d * v};
    const auto a = kin::inverse_nearest(sp, sl, S * X.inverse(), park);
    if (!a || !inside(sl, a->q, deg2rad(5))) continue;
    qs.push_back(a->q);
    qc.push_back(c->q);
  }
  // The solver's predicted standard deviations on these poses with the
  // configured noise (0.05 deg, 0.1 mm per axis on A, B and C), to stderr.
  {
    std::normal_distribution<double> N(0.0, 1.0);
    auto noisy = [&](const Pose& p) {
      const Vec3 w = deg2rad(0.05) * Vec3(N(g), N(g), N(g));
      return Pose{p.R * calib::so3_exp(w), p.t + 0.1 * Vec3(N(g), N(g), N(g))};
    };
    auto set = std::make_unique<calib::SampleSet>();
    for (std::size_t i = 0; i < qs.size(); ++i) {
      const Pose A = kin::forward(sp, qs[i]), C = kin::forward(cp, qc[i]);
      set->push_back(calib::Sample{noisy(A), noisy((A * X).inverse() * Y * C * Z), noisy(C)});
    }
    calib::RobustOptions ro;
    const auto out = calib::solve_robust(set->span(), ro);
    if (out) {
      const auto& r = *out;
      std::fprintf(stderr, "std X %.4f %.4f %.4f deg %.3f %.3f %.3f mm; Y %.4f %.4f %.4f deg %.3f %.3f %.3f mm\n",
                   r.std_X.rot_deg(0), r.std_X.rot_deg(1), r.std_X.rot_deg(2), r.std_X.trans_mm(0), r.std_X.trans_mm(1),
                   r.std_X.trans_mm(2), r.std_Y.rot_deg(0), r.std_Y.rot_deg(1), r.std_Y.rot_deg(2), r.std_Y.trans_mm(0),
                   r.std_Y.trans_mm(1), r.std_Y.trans_mm(2));
    } else {
      std::fprintf(stderr, "solve failed: %s\n", std::string(out.error().message()).c_str());
    }
  }
  std::printf("scan_robot_poses_deg = [\n");
  for (std::size_t i = 0; i < qs.size(); ++i) print_row(qs[i], i + 1 == qs.size());
  std::printf("]\ncut_robot_poses_deg = [\n");
  for (std::size_t i = 0; i < qc.size(); ++i) print_row(qc[i], i + 1 == qc.size());
  std::printf("]\n");
  return static_cast<int>(qs.size()) == n ? 0 : 1;
}

// A tool run by hand: a failure (an exception from the solver, say) is one
// line on stderr and exit 1, not an abort.
int main(int argc, char** argv) {
  try {
    return design(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cell_calib_pose_design: %s\n", e.what());
    return 1;
  }
}
