#include "mimetic/firmware/supervisor/supervisor.hpp"

namespace mimetic::firmware::supervisor {

const char* toString(Controller c) noexcept {
  switch (c) {
    case Controller::None:
      return "None";
    case Controller::HoldPosition:
      return "HoldPosition";
    case Controller::HomingTrajectory:
      return "HomingTrajectory";
    case Controller::MarkerImitation:
      return "MarkerImitation";
    case Controller::Interaction:
      return "Interaction";
    case Controller::CompliantHold:
      return "CompliantHold";
  }
  return "?";
}

Outcome Supervisor::handle(const Event& event, const Guards& guards, std::uint64_t tick) noexcept {
  Outcome out;
  out.from = state_;
  out.to = state_;
  const int row = findRow(state_, event);
  if (row < 0) {
    ++ignored_;
    out.kind = OutcomeKind::Ignored;
    out.why = "no transition for this event in this state";
    return out;
  }
  const Transition& t = kTransitions[static_cast<std::size_t>(row)];
  out.row = row;
  out.failed = firstFailing(t.guard, guards);
  if (out.failed != Condition::None) {
    out.kind = OutcomeKind::Rejected;
    out.why = failureText(out.failed);
  } else {
    out.kind = OutcomeKind::Transitioned;
    out.to = t.to;
    out.why = t.why;
    state_ = t.to;
    enteredAt_ = tick;
  }
  LogEntry entry;
  entry.tick = tick;
  entry.from = out.from;
  entry.to = out.to;
  entry.event = event;
  entry.kind = out.kind;
  entry.failed = out.failed;
  entry.row = static_cast<std::int16_t>(row);
  log_.append(entry);
  return out;
}

}  // namespace mimetic::firmware::supervisor
