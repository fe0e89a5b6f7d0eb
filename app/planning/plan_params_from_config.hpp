#pragma once
// The planner's parameters from the cell configuration (config [cutting],
// [capacity], [cutter], [cut_robot], the scanning robot's base from Y).
#include "algo/cloud/crop.hpp"
#include "algo/plan/plan_params.hpp"
#include "config/cell_config.hpp"

namespace ovicut::app {

// Y = {O1}->{O2}: the scanning robot's base in {O2} is Y^-1's origin.
plan::PlanParams plan_params_from_config(const config::CellConfig& cfg, const Pose& Y);
// The configured crop boxes (at most CropSet::kMaxCropBoxes; the rest ignored, false returned).
bool crop_set_from_config(const config::CellConfig& cfg, cloud::CropSet& out);

}  // namespace ovicut::app
