#include "sim/scan_design/design_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>

#include "algo/kinematics/opw.hpp"
#include "sim/scan_design/set_cover.hpp"
#include "sim/scanner/scan_set.hpp"
#include "sim/scanner/scan_pose_design.hpp"

namespace ovicut::sim {

std::vector<EnvelopeCarcass> envelope_carcasses(int per_family, std::uint64_t first_seed, int pool) {
  std::vector<EnvelopeCarcass> out;
  for (int family = 1; family <= 2; ++family) {
    struct Row {
      std::uint64_t seed;
      double v[7];  // height, width, top, neck, yaw, centre x, centre y
    };
    std::vector<Row> rows;
    for (int i = 0; i < pool; ++i) {
      const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(1000 * family + i);
      const CarcassModel c = family == 1 ? CarcassModel::random(seed) : CarcassModel::random_family2(seed);
      const auto& p = c.params();
      rows.push_back({seed,
                      {p.height_mm, c.truth().body_width_cut4, p.z_neck_mm + p.height_mm, p.z_neck_mm, p.yaw_deg,
                       p.centre_x_mm, p.centre_y_mm}});
    }
    // (column, largest?) in the order of the comment in design_scan.hpp
    const std::pair<int, bool> picks[] = {{0, true}, {0, false}, {1, true},  {1, false}, {2, true},  {3, false},
                                          {4, true}, {4, false}, {5, false}, {5, true},  {6, false}, {6, true}};
    const char* names[] = {"tallest",
                           "shortest",
                           "widest",
                           "narrowest",
                           "highest hind legs",
                           "lowest neck end",
                           "most yaw +",
                           "most yaw -",
                           "nearest centre line",
                           "farthest centre line",
                           "lowest-y centre line",
                           "highest-y centre line"};
    int taken = 0;
    for (std::size_t k = 0; k < std::size(picks) && taken < per_family; ++k) {
      const auto [col, largest] = picks[k];
      const auto it = std::max_element(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
        return largest ? a.v[col] < b.v[col] : a.v[col] > b.v[col];
      });
      const bool dup = std::any_of(out.begin(), out.end(), [&](const auto& e) { return e.seed == it->seed; });
      if (dup) continue;
      out.push_back({family, it->seed, names[k]});
      ++taken;
    }
  }
  return out;
}

CarcassModel make_carcass(const EnvelopeCarcass& e) {
  return e.family == 1 ? CarcassModel::random(e.seed) : CarcassModel::random_family2(e.seed);
}

Expected<Design, std::string> design_scan(const config::CellConfig& cfg, const plan::PlanParams& prm,
                                          const cloud::CropSet& crop, const DesignOptions& o) {
  Design d;
  DesignStats& st = d.stats;
  const std::vector<Candidate> cands = make_candidates(cfg, o.grid, o.keep_out, st.candidates);
  st.usable_candidates = static_cast<int>(cands.size());
  if (cands.empty()) return unexpected(std::string("no candidate pose is reachable and clear of the keep-out volumes"));
  st.carcasses = envelope_carcasses(o.per_family, o.first_seed);

  const ViewCheck view{cfg.scanner, cfg.sim};
  std::vector<Pose> reference;
  for (const auto& p : cfg.scan.poses) reference.push_back(scanner_in_O2(cfg.sim, p.flange));
  std::vector<std::vector<std::size_t>> sets(cands.size());
  std::vector<int> demand;
  std::vector<TargetKind> kinds;
  for (const auto& e : st.carcasses) {
    const CarcassModel carcass = make_carcass(e);
    auto targets = coverage_targets(cfg, prm, crop, carcass, e.seed, o.targets);
    if (!targets) {
      char what[96];
      std::snprintf(what, sizeof what, "carcass family %d seed %llu (%s): ", e.family,
                    static_cast<unsigned long long>(e.seed), e.why.c_str());
      return unexpected(what + targets.error());
    }
    for (auto& t : *targets) {
      double best = std::numeric_limits<double>::infinity();
      for (const Pose& T : reference) best = std::min(best, view_spacing(view, carcass, T, t));
      t.max_spacing_mm = std::isfinite(best) ? std::max(o.max_spacing_mm, o.reference_factor * best) : o.max_spacing_mm;
      if (t.kind == TargetKind::Hindleg && o.targets.hind_spacing_mm > 0) t.max_spacing_mm = o.targets.hind_spacing_mm;
    }
    const std::size_t base = demand.size();
    for (const auto& t : *targets) demand.push_back(t.views), kinds.push_back(t.kind);
    // Each candidate's view of this carcass's targets, on two threads.
    auto work = [&](std::size_t first) {
      for (std::size_t c = first; c < cands.size(); c += 2)
        for (std::size_t i = 0; i < targets->size(); ++i)
          if (sees(view, carcass, cands[c].scanner_O2, (*targets)[i])) sets[c].push_back(base + i);
    };
    std::thread other(work, 1);
    work(0);
    other.join();
  }
  st.targets = demand.size();
  for (int v : demand) st.target_views += static_cast<std::size_t>(v);
  const CoverResult cover = greedy_multicover(sets, demand, o.min_gain);
  st.shortfall = cover.shortfall;
  st.unmet_targets = cover.unmet_elements;
  st.gains = cover.gain;
  for (std::size_t e = 0; e < demand.size(); ++e) {
    const auto k = static_cast<std::size_t>(kinds[e]);
    ++st.kind_targets[k];
    if (cover.left[e] > 0) ++st.kind_unmet[k];
  }
  if (cover.chosen.size() > static_cast<std::size_t>(cfg.capacity.max_scans))
    return unexpected("the design needs " + std::to_string(cover.chosen.size()) +
                      " poses, more than capacity.max_scans = " + std::to_string(cfg.capacity.max_scans));

  // A short tour: nearest next pose in the scanning robot's joint-move time
  // (joint distance where no speeds are configured), from park.
  const Joints& speed = cfg.scan_robot.joint_speed;
  const bool timed = std::all_of(speed.begin(), speed.end(), [](double v) { return v > 0; });
  auto cost = [&](const Joints& a, const Joints& b) {
    if (timed) return kin::motion_time_s(a, b, speed);
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  };
  std::vector<std::size_t> left = cover.chosen, tour;
  Joints at = cfg.scan_robot.park;
  while (!left.empty()) {
    auto best = left.begin();
    for (auto it = left.begin(); it != left.end(); ++it)
      if (cost(at, cands[*it].q) < cost(at, cands[*best].q)) best = it;
    tour.push_back(*best);
    at = cands[*best].q;
    left.erase(best);
  }
  // 2-opt on the closed tour park -> poses -> park (the robot parks after
  // scanning): reverse a stretch wherever that shortens it.
  auto at_k = [&](std::size_t k) -> const Joints& {
    return k == 0 || k == tour.size() + 1 ? cfg.scan_robot.park : cands[tour[k - 1]].q;
  };
  for (bool better = true; better;) {
    better = false;
    for (std::size_t i = 1; i + 1 <= tour.size(); ++i)
      for (std::size_t j = i + 1; j <= tour.size(); ++j) {
        const double before = cost(at_k(i - 1), at_k(i)) + cost(at_k(j), at_k(j + 1));
        const double after = cost(at_k(i - 1), at_k(j)) + cost(at_k(i), at_k(j + 1));
        if (after < before - 1e-9) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i - 1),
                       tour.begin() + static_cast<std::ptrdiff_t>(j));
          better = true;
        }
      }
  }
  for (std::size_t k = 0; k <= tour.size(); ++k) st.tour_s += cost(at_k(k), at_k(k + 1));
  st.tour_timed = timed;
  std::vector<double> levels;
  for (std::size_t c : tour) levels.push_back(cands[c].height_mm);
  std::sort(levels.begin(), levels.end(), std::greater<>());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  std::map<int, int> next_index;
  for (std::size_t c : tour) {
    config::ScanPose p = cands[c].pose;
    p.area = static_cast<int>(std::find(levels.begin(), levels.end(), cands[c].height_mm) - levels.begin()) + 1;
    p.index = ++next_index[p.area];
    d.poses.push_back(p);
    st.chosen_labels.push_back(cands[c].label);
  }
  return d;
}

std::string design_toml(const Design& d, const DesignOptions& o) {
  const DesignStats& st = d.stats;
  std::string s = "# Scan poses designed by `ovicut design-scan` (docs/cell.md, \"Scan pose design\"):\n";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "# %zu poses cover %zu targets (%zu views) on %zu carcasses of the size envelope at <= %.1f mm\n"
                "# point spacing (min gain %zu); %zu views on %zu targets left unseen; %d of %d candidates usable\n"
                "# (%d unreachable, %d in a keep-out volume).\n",
                d.poses.size(), st.targets, st.target_views, st.carcasses.size(), o.max_spacing_mm, o.min_gain,
                st.shortfall, st.unmet_targets, st.usable_candidates, st.candidates.generated,
                st.candidates.unreachable, st.candidates.collides);
  s += buf;
  s += "# carcasses:";
  for (const auto& e : st.carcasses) {
    std::snprintf(buf, sizeof buf, " f%d/%llu", e.family, static_cast<unsigned long long>(e.seed));
    s += buf;
  }
  s += "\n";
  for (std::size_t i = 0; i < d.poses.size(); ++i) {
    std::snprintf(buf, sizeof buf, "# area %d index %d: %s\n", d.poses[i].area, d.poses[i].index,
                  st.chosen_labels[i].c_str());
    s += buf;
  }
  s += "\n";
  s += scan_poses_toml(d.poses);
  return s;
}

}  // namespace ovicut::sim
