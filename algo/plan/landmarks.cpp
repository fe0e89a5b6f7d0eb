#include "algo/plan/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ovicut::plan {
namespace {

constexpr std::size_t kTipRank = EndFinder::kTipRank;
constexpr double kEndBandMm = 1.0;  // support of z_neck / z_hindleg: points within this of the extreme

PlanError unsupported(const char* what, const LandmarkSupport& s, const char* why) {
  return make_error(PlanErrorCode::LandmarkUnsupported, "%s not supported: %zu points, spread %.2f mm (%s)", what,
                    s.points, s.spread_mm, why);
}

}  // namespace

Expected<Landmarks, PlanError> find_landmarks(std::span<const cloud::Point> cloud, const PlanParams& prm) {
  EndFinder tips;
  tips.reserve(EndFinder::kMaxCandidates);
  CentreLine centre;
  centre.reserve(cloud.size());
  return find_landmarks(cloud, prm, TipCloud{cloud, {}}, tips, centre);
}

Expected<Landmarks, PlanError> find_landmarks(std::span<const cloud::Point> cloud, const PlanParams& prm,
                                              const TipCloud& tip_cloud, EndFinder& tips, CentreLine& centre,
                                              TipVisibility* view) {
  if (cloud.size() < 100)
    return unexpected(make_error(PlanErrorCode::EmptyCloud, "empty cloud: %zu points after filtering", cloud.size()));
  Landmarks lm;
  const MiddleThird mt = middle_third(cloud);
  lm.z_min = mt.z_min;
  lm.z_max = mt.z_max;
  const double zmax = mt.z_max, m0 = mt.lo, m1 = mt.hi;
  // Centre line: the area-weighted centroid of the surface in the middle
  // third (centre_line.hpp), on the voxels before the density filter: the
  // filter removes real surface where the scans see it only at grazing
  // angles (a third of a flank's voxels, two thirds with half the points;
  // docs/planning.md); its verdict is used per angle bin.
  CentreEstimate ce;
  if (!centre.estimate(tip_cloud.voxels, tip_cloud.kept, m0, m1, ce))
    return unexpected(make_error(PlanErrorCode::EmptyCloud, "no surface contour in the middle third of the height"));
  const Eigen::Vector2d c = ce.centre;
  lm.centre = c;
  lm.support[0] = LandmarkSupport{ce.points, ce.spread_mm};
  double body_reach = 0;
  for (const auto& p : cloud)
    if (p.z() >= m0 && p.z() <= m1) body_reach = std::max(body_reach, (p.head<2>().cast<double>() - c).norm());
  const double r2 = prm.centre_radius_mm * prm.centre_radius_mm;
  double z_neck = std::numeric_limits<double>::max();
  for (const auto& p : cloud)
    if ((p.head<2>().cast<double>() - c).squaredNorm() <= r2) z_neck = std::min(z_neck, static_cast<double>(p.z()));
  if (z_neck == std::numeric_limits<double>::max())
    return unexpected(
        make_error(PlanErrorCode::EmptyCloud, "no points within %.0f mm of the centre line", prm.centre_radius_mm));
  // z_neck and z_hindleg with the filter's trimmed ends put back (end_finder.hpp)
  EndFinder::Extreme neck_end, top_end;
  if (tips.extreme_z(tip_cloud, c, prm.centre_radius_mm, z_neck, -1, kEndBandMm, neck_end) != TipStatus::Ok ||
      tips.extreme_z(tip_cloud, c, 0.0, zmax, +1, kEndBandMm, top_end) != TipStatus::Ok)
    return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                 "z_neck or z_hindleg not supported: more than %zu points near the end",
                                 tips.capacity()));
  z_neck = neck_end.z;
  lm.z_neck = z_neck;
  lm.z_hindleg = top_end.z;
  lm.support[1] = LandmarkSupport{neck_end.points, neck_end.sd_z};
  lm.support[4] = LandmarkSupport{top_end.points, top_end.sd_z};
  // Foreleg tips: on each side of the centre line (in y), below half the
  // height between z_neck and z_hindleg, the largest horizontal distance
  // from the centre line (kTipRank-th farthest point), then the
  // area-weighted centroid of the points within tip_band_mm of it.
  const double top = z_neck + 0.5 * (zmax - z_neck);
  std::array<std::array<double, kTipRank>, 2> far{};
  for (auto& f : far) f.fill(-1.0);
  for (const auto& p : cloud) {
    if (p.z() < z_neck || p.z() > top) continue;
    const Eigen::Vector2d d = p.head<2>().cast<double>() - c;
    auto& f = far[d.y() < 0 ? 0 : 1];
    const double r = d.norm();
    if (r <= f.back()) continue;
    std::size_t i = kTipRank - 1;
    for (; i > 0 && f[i - 1] < r; --i) f[i] = f[i - 1];
    f[i] = r;
  }
  const double need = body_reach + prm.foreleg_min_reach_mm;
  for (std::size_t s = 0; s < 2; ++s) {
    const double reach = std::max(far[s].front(), 0.0);
    if (far[s].back() < need)
      return unexpected(make_error(PlanErrorCode::MissingForeleg,
                                   "missing foreleg on the %s side: farthest point %.0f mm from the centre line, "
                                   "a foreleg reaches at least %.0f mm",
                                   s == 0 ? "low-y" : "high-y", reach, need));
  }
  std::array<TipEstimate, 2> tip_est{};
  for (std::size_t s = 0; s < 2; ++s) {
    TipEstimate& tip = tip_est[s];
    const TipStatus st = tips.find(tip_cloud, c, z_neck, top, static_cast<int>(s), far[s].back(), prm.tip_band_mm, tip);
    static constexpr std::array<const char*, 2> kSide{"low-y", "high-y"};
    if (st == TipStatus::TooManyCandidates)
      return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                   "foreleg tip on the %s side not supported: more than %zu points near its end",
                                   kSide[s], tips.capacity()));
    if (st != TipStatus::Ok)
      return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                   "foreleg tip on the %s side not supported: no surface patch at its end", kSide[s]));
    lm.foreleg_tip[s] = tip.tip;
    lm.support[2 + s] = LandmarkSupport{tip.points, tip.sd_z};
    if (view) check_band_against_scans(*view, cloud, tips, c, prm, tip);
    lm.tip_band[s] = TipBandSupport{tip.centroid_shift_z, tip.end_radius, tip.missing_seen_mm2, tip.hole_shift_z,
                                    tip.beyond_seen_mm2};
  }
  lm.z_foreleg = 0.5 * (lm.foreleg_tip[0].z() + lm.foreleg_tip[1].z());
  // Support: enough points under each tip and at the neck's end (the
  // spread is reported, not tested: a tip band's spread is its geometry,
  // ~6-8 mm on a rounded end, not noise).
  {
    static constexpr std::array<const char*, 5> kNames{"centre line", "z_neck", "foreleg tip on the low-y side",
                                                       "foreleg tip on the high-y side", "z_hindleg"};
    for (std::size_t k = 1; k < 5; ++k) {
      const LandmarkSupport& sp = lm.support[k];
      const bool tip = k == 2 || k == 3;
      const auto min_n = static_cast<std::size_t>(std::max(1, tip ? prm.min_tip_points : prm.min_neck_points));
      if (k != 4 && sp.points < min_n) return unexpected(unsupported(kNames[k], sp, "too few points"));
    }
  }
  // and each tip's band seen whole (band_support.hpp)
  for (std::size_t s = 0; s < 2; ++s)
    if (auto ok = check_tip_band(tip_est[s], s, prm); !ok) return unexpected(ok.error());
  if (!(lm.z_neck < lm.z_foreleg && lm.z_foreleg < lm.z_hindleg))
    return unexpected(make_error(PlanErrorCode::LandmarksOutOfOrder,
                                 "landmarks out of order: z_neck %.1f, z_foreleg %.1f, z_hindleg %.1f mm "
                                 "(need z_neck < z_foreleg < z_hindleg)",
                                 lm.z_neck, lm.z_foreleg, lm.z_hindleg));
  const double height = lm.z_hindleg - lm.z_neck;
  if (height < prm.height_min_mm || height > prm.height_max_mm)
    return unexpected(make_error(PlanErrorCode::HeightOutOfRange,
                                 "height out of range: z_hindleg - z_neck = %.0f mm, allowed %.0f..%.0f mm", height,
                                 prm.height_min_mm, prm.height_max_mm));
  return lm;
}

void check_band_against_scans(TipVisibility& view, std::span<const cloud::Point> cloud, const EndFinder& tips,
                              const Eigen::Vector2d& centre, const PlanParams& prm, TipEstimate& tip) {
  if (!view.has_scanners() || !tip.end_fitted || std::abs(tip.centroid_shift_z) <= prm.max_tip_centroid_shift_mm)
    return;
  const BandOnEnd band{centre, tip.d_max, prm.tip_band_mm, tip.tip, tip.end_centre, tip.end_radius};
  const BandHole h = view.band_hole(cloud, tips.candidates(), tips.counted(), tips.band_area(), band, prm.scan_view);
  tip.hole_checked = true;
  tip.missing_mm2 = h.missing_mm2;
  tip.missing_seen_mm2 = h.missing_seen_mm2;
  tip.hole_shift_z = h.shift_z;
  tip.beyond_seen_mm2 = h.beyond_seen_mm2;
}

Expected<void, PlanError> check_tip_band(const TipEstimate& tip, std::size_t side, const PlanParams& prm) {
  static constexpr std::array<const char*, 2> kSide{"low-y", "high-y"};
  const char* name = kSide[side < 2 ? side : 1];
  if (!tip.end_fitted)
    return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                 "foreleg tip on the %s side not supported: its band (%zu points) fits no round end",
                                 name, tip.points));
  const double shift = tip.centroid_shift_z;
  if (std::abs(shift) <= prm.max_tip_centroid_shift_mm) return {};
  if (tip.hole_checked) {
    if (tip.beyond_seen_mm2 > prm.max_tip_beyond_seen_mm2)
      return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                   "foreleg tip on the %s side not supported: a hole in the scans hides its end: "
                                   "%.0f mm2 of its round end beyond its largest distance that a scan pose sees is "
                                   "missing",
                                   name, std::min(tip.beyond_seen_mm2, 1e5)));
    if (std::abs(tip.hole_shift_z) <= prm.max_tip_hole_shift_mm) return {};
    return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                                 "foreleg tip on the %s side not supported: a hole in the scans: %.0f mm2 of its band "
                                 "that a scan pose sees is missing (it would move the tip %.1f mm %s)",
                                 name, std::min(tip.missing_seen_mm2, 1e5), std::min(std::abs(tip.hole_shift_z), 1e3),
                                 tip.hole_shift_z > 0 ? "up" : "down"));
  }
  return unexpected(make_error(PlanErrorCode::LandmarkUnsupported,
                               "foreleg tip on the %s side not supported: band centroid %.1f mm %s the centre of its "
                               "round end (r %.1f mm, %zu points): the band's %s part is not seen",
                               name, std::abs(shift), shift > 0 ? "above" : "below", tip.end_radius, tip.points,
                               shift > 0 ? "lower" : "upper"));
}

std::array<double, 6> cut_heights(const Landmarks& lm, const PlanParams& prm) {
  std::array<double, 6> z{};
  z[0] = lm.z_neck + prm.neck_ratio * (lm.z_foreleg - lm.z_neck);
  for (std::size_t i = 0; i < 5; ++i) z[i + 1] = lm.z_foreleg + prm.ratios[i] * (lm.z_hindleg - lm.z_foreleg);
  return z;
}

}  // namespace ovicut::plan
