#include "mimetic/firmware/shell/backend.hpp"

namespace mimetic::firmware::shell {

std::string_view topicName(Topic topic) noexcept {
  switch (topic) {
    case Topic::Status:
      return "status";
    case Topic::State:
      return "state";
    case Topic::Joints:
      return "joints";
    case Topic::Markers:
      return "markers";
    case Topic::Ft:
      return "ft";
    case Topic::Bus:
      return "bus";
    case Topic::Faults:
      return "faults";
    case Topic::Loop:
      return "loop";
    case Topic::Primitives:
      return "primitives";
    case Topic::Recognize:
      return "recognize";
  }
  return "?";
}

std::string_view modeName(Mode mode) noexcept {
  switch (mode) {
    case Mode::Imitation:
      return "imitation";
    case Mode::Interaction:
      return "interaction";
    case Mode::Teaching:
      return "teaching";
    case Mode::Idle:
      return "idle";
  }
  return "?";
}

}  // namespace mimetic::firmware::shell
