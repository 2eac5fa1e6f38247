#pragma once
// The plant's text commands, as the control socket and `--inject` take them (one command a
// line, words separated by blanks):
//
//   fault JOINT CODE                 drive fault: EMCY CODE (hex, e.g. 2310 or 0x2310) + Fault
//   heartbeat stop|resume JOINT      stop / resume the drive's heartbeat (and boot-up)
//   sdo-abort JOINT INDEX:SUB CODE   next SDO access to INDEX:SUB (hex) aborts with CODE (hex)
//   saturate WRIST on|off            force the sensor's gauges to their limits
//   ft-status WRIST WORD             the sensor's status word (hex; 0 clears)
//   wrench WRIST FX FY FZ TX TY TZ   the wrench the sensor feels [N, Nm] (with --robot: added
//                                    to the hand's weight and contact)
//   contact WRIST X Y Z R K | off    a sphere (centre [m] in the robot base frame, radius [m],
//                                    stiffness [N/m]) the hand presses into (needs --robot)
//   silence BUS on|off               the bus's devices stop / resume sending
//   status                           the plant's report
//   quit                             stop the plant
//
// parsePlantCommand is pure (no plant needed) and throws std::invalid_argument with a one-line
// message for every malformed command; executePlantCommand applies one. Not real-time code.

#include <cstdint>
#include <string>
#include <string_view>

#include "mimetic/plant/plant.hpp"

namespace mimetic::plant {

struct PlantCommand {
  enum class Kind : std::uint8_t {
    Fault,
    HeartbeatStop,
    HeartbeatResume,
    SdoAbort,
    Saturate,
    FtStatus,
    SetWrench,
    Contact,
    Silence,
    Status,
    Quit,
  };
  Kind kind = Kind::Status;
  std::string target;           ///< joint, wrist or bus name
  std::uint16_t code = 0;       ///< Fault: EMCY code; FtStatus: status word
  std::uint16_t index = 0;      ///< SdoAbort
  std::uint8_t subIndex = 0;    ///< SdoAbort
  std::uint32_t abortCode = 0;  ///< SdoAbort
  bool on = false;              ///< Saturate, Silence, Contact
  Wrench wrench{};              ///< SetWrench [N, Nm]
  ContactBody contact;          ///< Contact (on): the sphere, robot base frame
};

/// Parses one command (leading/trailing blanks and a trailing newline are ignored). Throws
/// std::invalid_argument, e.g. "fault: expected 'fault JOINT CODE', got 1 argument",
/// "sdo-abort: INDEX:SUB '6060' has no ':SUB'", "unknown command 'fualt' (commands: ...)".
PlantCommand parsePlantCommand(std::string_view line);

/// Applies `command` to `plant`; returns the reply: "ok", or for `status` "ok\n" + the report.
/// Throws std::invalid_argument for unknown names (from the plant's lookups).
std::string executePlantCommand(Plant& plant, const PlantCommand& command);

/// Parses and applies one line; a bad command or name is a reply, never an exception: "ok",
/// "ok\n<report>" or "error: <message>" (only std::bad_alloc escapes).
/// `quit` is set when the command was `quit`.
std::string handlePlantCommand(Plant& plant, std::string_view line, bool& quit);

}  // namespace mimetic::plant
