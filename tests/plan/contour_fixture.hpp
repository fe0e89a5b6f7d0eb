#pragma once
// The contour tracer run once on a test's slab, as the planner runs it: one
// place for the capacities and the status check the contour tests share.
#include <gtest/gtest.h>

#include <span>
#include <vector>

#include "algo/plan/contour.hpp"

namespace ovicut::test {

struct Traced {
  std::vector<plan::ContourPoint> out;
  int parts = 0;
};

// Traces the slab at height z0 (the sparse voxels, if any, continue its ends);
// a status other than Ok fails the calling test.
inline Traced trace_slab(std::span<const cloud::Point> slab, double z0, std::span<const cloud::Point> sparse = {}) {
  plan::ContourTracer t;
  t.reserve(slab.size(), 4096, 400);
  Traced r;
  r.out.reserve(400);
  plan::ContourParams prm;
  prm.z0 = z0;
  EXPECT_EQ(t.trace(slab, prm, r.out, r.parts, sparse), plan::ContourStatus::Ok);
  return r;
}

}  // namespace ovicut::test
