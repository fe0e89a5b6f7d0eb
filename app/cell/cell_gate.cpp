// The Cell as the robot links' CommandGate: every motion command becomes a
// Request and passes the interlock table (interlocks.hpp) before a frame is sent.
#include "app/cell/cell.hpp"

namespace ovicut::app {

bool Cell::permit(const drivers::RobotLink& link, drivers::RobotCommand cmd, int arg) {
  using C = drivers::RobotCommand;
  if (cmd == C::ResetFault || cmd == C::RequestPose || cmd == C::None) return true;  // no motion
  Request r;
  r.robot = &link == &scan_link_ ? Robot::Scanning : Robot::Cutting;
  r.kind = RequestKind::RobotMotion;
  r.toward_safe_zone = cmd == C::Park || cmd == C::Sterilise || cmd == C::Retract;  // out of the carcass
  // Odd path ids are cuts (approach to retract), even ones transits (cell_cycle.cpp).
  if (cmd == C::RunPath && (arg % 2) == 1) r.kind = RequestKind::CutPath;
  // Motion only in the states that move robots: the cycle, resetting (park), completing.
  const bool state_moves = state_ == State::Execute || state_ == State::Resetting || state_ == State::Completing ||
                           state_ == State::Suspending;
  const InterlockRule* rule = InterlockMutator::gate(*this, r);
  if (rule == nullptr && state_moves) return true;
  ++refused_;
  raise(AlarmCode::InterlockRefused, now_, static_cast<std::int32_t>(r.robot), rule != nullptr ? rule->id : "state");
  return false;
}

}  // namespace ovicut::app
