#pragma once
// Errors of the CAN layer: the std::error_code values the channels report (CanErrc, category
// "mimetic.can"), and the decoded content of a controller error frame (CanBusError, after
// linux/can/error.h) with a readable description for logs and fault messages.

#include <cstdint>
#include <string>
#include <system_error>
#include <type_traits>

#include "mimetic/hal/can/can_frame.hpp"

namespace mimetic::hal::can {

/// Error codes of the CAN channels that are not plain errno values (those are reported in
/// std::system_category; "nothing pending" is std::errc::operation_would_block).
enum class CanErrc {
  invalid_id = 1,          ///< identifier above 0x7FF (standard) or 0x1FFFFFFF (extended)
  invalid_length,          ///< > 8 bytes classic, or not an FD length (0-8,12,16,20,24,32,48,64)
  fd_not_enabled,          ///< an FD frame on a channel opened without CAN FD
  invalid_flags,           ///< remote FD frame, bit-rate switch without FD, or an error frame sent
  malformed_frame,         ///< the kernel returned a record of unexpected size
  no_kernel_can_support,   ///< socket(PF_CAN) failed: EAFNOSUPPORT (no CAN in this kernel)
  no_can_raw_support,      ///< socket(PF_CAN, CAN_RAW) failed: EPROTONOSUPPORT (no can-raw module)
  interface_not_found,     ///< no network interface of that name
  invalid_interface_name,  ///< empty or longer than IFNAMSIZ-1 characters
  not_a_can_interface,     ///< the interface exists but is not a CAN device (ARPHRD_CAN)
  interface_not_fd_capable,  ///< CAN FD requested on an interface whose MTU is not CANFD_MTU (72)
  too_many_filters,          ///< more receive filters than the kernel accepts (CAN_RAW_FILTER_MAX)
  not_open,                  ///< I/O on a closed channel
};

const std::error_category& canCategory() noexcept;
std::error_code make_error_code(CanErrc e) noexcept;

/// Valid CAN FD payload lengths are 0..8, 12, 16, 20, 24, 32, 48, 64.
constexpr bool isValidFdLength(std::uint8_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

/// Fault state of a CAN controller as its error frames report it.
enum class CanBusState : std::uint8_t { active, warning, passive, busOff };
const char* toString(CanBusState s) noexcept;

/// An error frame decoded (linux/can/error.h). The class bits say which parts are valid; the
/// detail bytes keep the kernel's values. Real-time safe to produce (decodeErrorFrame).
struct CanBusError {
  // error class (CanFrame::id of an error frame)
  bool txTimeout = false;           ///< TX timeout reported by the driver
  bool lostArbitration = false;     ///< lost arbitration, at bit arbitrationBit (0 = unknown)
  bool controllerProblem = false;   ///< see controller* below
  bool protocolViolation = false;   ///< see protocolType / protocolLocation
  bool transceiverProblem = false;  ///< see transceiverStatus
  bool ackMissing = false;          ///< no ACK on transmission: nobody else on the bus
  bool busOff = false;              ///< the controller went bus-off
  bool busError = false;            ///< bus error (may flood)
  bool restarted = false;           ///< the controller restarted (after bus-off)
  bool countersValid = false;       ///< txErrorCounter / rxErrorCounter hold values
  // details (CanFrame::data)
  std::uint8_t arbitrationBit = 0;     ///< data[0]
  std::uint8_t controllerStatus = 0;   ///< data[1]: CAN_ERR_CRTL_* bits
  std::uint8_t protocolType = 0;       ///< data[2]: CAN_ERR_PROT_* bits
  std::uint8_t protocolLocation = 0;   ///< data[3]: CAN_ERR_PROT_LOC_* value
  std::uint8_t transceiverStatus = 0;  ///< data[4]: CAN_ERR_TRX_* value
  std::uint8_t txErrorCounter = 0;     ///< data[6] (TEC)
  std::uint8_t rxErrorCounter = 0;     ///< data[7] (REC)

  bool rxOverflow() const noexcept { return (controllerStatus & 0x01U) != 0; }
  bool txOverflow() const noexcept { return (controllerStatus & 0x02U) != 0; }
  bool errorWarning() const noexcept { return (controllerStatus & 0x0CU) != 0; }
  bool errorPassive() const noexcept { return (controllerStatus & 0x30U) != 0; }
  bool backToActive() const noexcept { return (controllerStatus & 0x40U) != 0; }
  /// The worst state this frame reports (bus-off > passive > warning > active).
  CanBusState state() const noexcept;
};

/// Decodes an error frame (frame.error set). Returns false, leaving `out` untouched, when the
/// frame is not an error frame. Real-time safe.
bool decodeErrorFrame(const CanFrame& frame, CanBusError& out) noexcept;

/// A readable one-line description, e.g. "bus-off; controller: TX error passive; no ACK on
/// transmission; TEC 255 REC 0". Allocates: not for the real-time path.
std::string describe(const CanBusError& e);

}  // namespace mimetic::hal::can

template <>
struct std::is_error_code_enum<mimetic::hal::can::CanErrc> : std::true_type {};
