#pragma once
// The plan as a picture (--svg): the merged, filtered cloud seen from the
// back (the scanning robot's side: y to the right, z up) and from the side
// (from -y: x to the right, z up), same scale; the centre line, the
// landmarks (dashed lines with their heights in mm, the foreleg tips
// circled), the seven cuts drawn in colour and numbered at their first
// waypoint, each horizontal cut's height labelled in mm, and a legend.
#include <span>
#include <string>

#include "algo/cloud/point_cloud.hpp"
#include "algo/plan/plan_types.hpp"

namespace ovicut::app {

std::string plan_svg_text(const plan::Plan& plan, std::span<const cloud::Point> cloud, const std::string& title);

}  // namespace ovicut::app
