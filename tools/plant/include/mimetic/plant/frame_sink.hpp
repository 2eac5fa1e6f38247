#pragma once
// Where an emulated device puts the frames it transmits. The plant gives each device the sink
// of its bus (a CAN channel that a bus-silence injection can mute); unit tests give a recorder.

#include "mimetic/hal/can/can_frame.hpp"

namespace mimetic::plant {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  /// Transmits one frame (or drops it, counted, when the bus is silenced or its queue is full).
  /// Real-time safe in every implementation of this library: no allocation, no blocking.
  virtual void emit(const hal::can::CanFrame& frame) noexcept = 0;

 protected:
  FrameSink() = default;
};

}  // namespace mimetic::plant
