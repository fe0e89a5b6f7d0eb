#include "algo/plan/plan_types.hpp"

namespace ovicut::plan {

const char* to_string(PlanErrorCode c) {
  switch (c) {
    case PlanErrorCode::EmptyCloud:
      return "empty cloud";
    case PlanErrorCode::HeightOutOfRange:
      return "height out of range";
    case PlanErrorCode::WidthOutOfRange:
      return "body width out of range";
    case PlanErrorCode::FacingOutOfRange:
      return "facing out of range";
    case PlanErrorCode::LandmarksOutOfOrder:
      return "landmarks out of order";
    case PlanErrorCode::MissingForeleg:
      return "missing foreleg";
    case PlanErrorCode::LandmarkUnsupported:
      return "landmark not supported";
    case PlanErrorCode::SlabTooFewPoints:
      return "slab with too few points";
    case PlanErrorCode::TooManyWaypoints:
      return "too many waypoints";
    case PlanErrorCode::Degenerate:
      return "degenerate geometry";
    case PlanErrorCode::Unreachable:
      return "unreachable";
  }
  return "unknown";
}

}  // namespace ovicut::plan
