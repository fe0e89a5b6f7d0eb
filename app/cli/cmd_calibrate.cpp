// `ovicut calibrate` (spec interfaces.md): sample file -> AXB = YCZ -> calib.json.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "algo/calib/model_check.hpp"
#include "algo/calib/paper.hpp"
#include "algo/calib/robust.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/exit_codes.hpp"
#include "app/support/atomic_file.hpp"
#include "app/calibration/calib_json.hpp"
#include "app/calibration/residual_svg.hpp"
#include "app/calibration/sample_file.hpp"

namespace ovicut::cli {
namespace {

void print_std(const char* name, const calib::PoseStd& s) {
  std::printf("  %s: rotation %.4f %.4f %.4f deg, translation %.4f %.4f %.4f mm\n", name, s.rot_deg(0), s.rot_deg(1),
              s.rot_deg(2), s.trans_mm(0), s.trans_mm(1), s.trans_mm(2));
}

// Whether the residuals fit the noise model, and the largest residuals with
// both robots' flange positions, so that an error tied to a pose stands out.
void print_model_check(calib::SampleSpan s, const calib::CalibResult& r) {
  const calib::ModelCheck c = calib::check_model(s, r);
  std::printf("model check: %s\n", c.consistent() ? "the residuals are consistent with the noise model"
                                                  : "the residuals are NOT consistent with the noise model");
  std::printf("  prior noise: variance factor %.3g (band 1 +- %.3g)%s\n", c.prior_variance_factor, c.prior_band,
              c.prior_consistent ? "" : ": the configured noise is wrong");
  std::printf("  tail: %zu inliers above the chi2(6) 95 %% quantile, %.1f expected (z %.1f)%s\n", c.tail_count,
              c.tail_expected, c.tail_z, c.tail_consistent ? "" : ": errors not Gaussian");
  std::printf("  rejected: %zu, %.1f expected on clean data%s\n", c.rejected, c.rejected_expected,
              c.rejected_consistent ? "" : ": more than the noise explains");
  std::printf("  residual correlation with the nearest pose: robot 1 %.2f, robot 2 %.2f (white noise < %.2f)%s\n",
              c.corr_robot1, c.corr_robot2, c.corr_limit,
              c.pose_consistent ? "" : ": errors repeat at neighbouring poses (kinematic or model error)");
  std::array<std::size_t, 5> top{};  // indices by descending chi2
  std::size_t k = 0;
  for (std::size_t i = 0; i < r.residuals.size(); ++i) {
    if (k == top.size() && r.residuals[i].chi2 <= r.residuals[top[k - 1]].chi2) continue;
    std::size_t j = k < top.size() ? k++ : k - 1;
    top[j] = i;
    for (; j > 0 && r.residuals[top[j]].chi2 > r.residuals[top[j - 1]].chi2; --j) std::swap(top[j], top[j - 1]);
  }
  std::printf("  largest residuals (sample: deg, mm, chi2; robot 1 flange mm; robot 2 flange mm):\n");
  for (std::size_t t = 0; t < k; ++t) {
    const std::size_t i = top[t];
    const auto& x = r.residuals[i];
    std::printf("    %zu: %.3f, %.3f, %.1f%s; (%.0f, %.0f, %.0f); (%.0f, %.0f, %.0f)\n", i, x.rot_deg, x.trans_mm,
                x.chi2, x.outlier ? " outlier" : "", s[i].A.t(0), s[i].A.t(1), s[i].A.t(2), s[i].C.t(0), s[i].C.t(1),
                s[i].C.t(2));
  }
}

}  // namespace

int run_calibrate(const config::CellConfig& cfg, const CalibrateOptions& o) {
  if (o.samples.empty()) throw InputError("calibrate: --samples FILE is required");
  if (o.out.empty()) throw InputError("calibrate: --out FILE is required");
  if (o.method != "robust" && o.method != "paper")
    throw InputError("calibrate: --method must be robust or paper, not '" + o.method + "'");
  if (o.init != "identity" && o.init != "closed-form")
    throw InputError("calibrate: --init must be identity or closed-form, not '" + o.init + "'");
  const double noise_deg = o.noise_rot_deg.value_or(cfg.calibration.noise_rot_deg);
  const double noise_mm = o.noise_mm.value_or(cfg.calibration.noise_mm);
  if (!(noise_deg > 0) || !std::isfinite(noise_deg))
    throw InputError("calibrate: --noise-rot-deg must be a number > 0");
  if (!(noise_mm > 0) || !std::isfinite(noise_mm)) throw InputError("calibrate: --noise-mm must be a number > 0");

  const bool robust = o.method == "robust";
  const calib::PaperInit init = o.init == "closed-form" ? calib::PaperInit::ClosedForm : calib::PaperInit::Identity;
  const std::size_t need = robust ? calib::kMinSamplesRobust : calib::min_samples_paper(init);
  const std::size_t cap = static_cast<std::size_t>(std::max(0, cfg.capacity.max_calibration_samples));
  auto samples = std::make_unique<calib::SampleSet>();
  auto rd =
      app::read_sample_file(o.samples, need, cap, "method " + o.method + (robust ? "" : " --init " + o.init), *samples);
  if (!rd) throw InputError(rd.error());

  const calib::NoiseModel nm{deg2rad(noise_deg), noise_mm};
  auto out = std::make_unique<calib::CalibOutcome>(unexpected(calib::CalibError{}));
  const auto t0 = std::chrono::steady_clock::now();
  if (robust) {
    calib::RobustOptions ro;
    ro.noise = nm;
    *out = calib::solve_robust(samples->span(), ro);
  } else {
    calib::PaperOptions po;
    po.mu = cfg.calibration.mu;
    po.m = cfg.calibration.svrg_m;
    po.eta0 = cfg.calibration.eta0;
    po.max_iterations = cfg.calibration.max_iterations;
    po.tolerance = cfg.calibration.tolerance;
    po.init = init;
    po.noise = nm;
    *out = calib::solve_paper(samples->span(), po);
  }
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
  if (!*out) {
    std::fprintf(stderr, "%s: %.*s\n", o.samples.c_str(), static_cast<int>(out->error().message().size()),
                 out->error().message().data());
    return kExitFailed;
  }
  const calib::CalibResult& r = **out;
  app::CalibFile file = app::calib_file_from_result(r);
  file.solve_time_us = us;
  file.date = app::format_iso8601_utc(std::chrono::system_clock::now());
  file.noise_rot_deg = noise_deg;
  file.noise_mm = noise_mm;
  if (auto w = app::write_calib_json(o.out, file); !w) throw EnvironmentError(w.error().what);
  if (!o.svg.empty()) {
    const std::string title = "ovicut calibrate (" + o.method + "): " + o.samples;
    if (auto w = app::write_file_atomically(o.svg, app::residual_svg(file, title)); !w)
      throw EnvironmentError(w.error().what);
  }

  std::printf("calibrate: method %s, %zu samples read, %zu used, %zu outliers\n", o.method.c_str(), samples->size(),
              r.samples_used, r.outliers.size());
  for (auto i : r.outliers)
    std::printf("  outlier sample %u: %.3f deg, %.3f mm\n", static_cast<unsigned>(i), r.residuals[i].rot_deg,
                r.residuals[i].trans_mm);
  std::printf("rms residual: %.4f deg, %.4f mm (noise model %.3g deg / %.3g mm per pose, variance factor %.3g)\n",
              r.rms_rot_deg, r.rms_trans_mm, noise_deg, noise_mm, r.variance_factor);
  if (r.noise.estimated)
    std::printf(
        "noise estimated from the data: %.4f +- %.4f deg, %.4f +- %.4f mm per pose, orientation error %.4f +- %.4f "
        "deg (prior variance factor %.3g)\n",
        r.noise.rot_deg, r.noise.rot_deg_std, r.noise.trans_mm, r.noise.trans_mm_std, r.noise.orient_deg,
        r.noise.orient_deg_std, r.noise.prior_variance_factor);
  print_model_check(samples->span(), r);
  std::printf("standard deviations (1 sigma):\n");
  print_std("X", r.std_X);
  print_std("Y", r.std_Y);
  print_std("Z", r.std_Z);
  if (robust)
    std::printf("solve time: %lld us (%d Levenberg-Marquardt iterations)\n", static_cast<long long>(us), r.iterations);
  else
    std::printf("solve time: %lld us (%s after %d iterations, gradient norm %.3g, objective %.3g)\n",
                static_cast<long long>(us), r.converged ? "converged" : "NOT converged", r.iterations, r.gradient_norm,
                r.objective);
  if (!robust && !r.converged)
    std::fprintf(stderr, "%s: warning: method paper did not converge after %d iterations (gradient norm %.3g)\n",
                 o.samples.c_str(), r.iterations, r.gradient_norm);
  std::printf("wrote %s%s%s\n", o.out.c_str(), o.svg.empty() ? "" : " and ", o.svg.c_str());
  return kExitOk;
}

}  // namespace ovicut::cli
