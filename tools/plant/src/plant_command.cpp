// The plant's text commands: a pure parser and the glue that applies them.
#include "mimetic/plant/plant_command.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mimetic::plant {

namespace {

constexpr const char* kCommandList =
    "fault, heartbeat, sdo-abort, saturate, ft-status, wrench, contact, silence, status, quit";

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

[[noreturn]] void fail(std::string_view command, const std::string& problem) {
  throw std::invalid_argument(std::string(command) + ": " + problem);
}

void expectArguments(const std::vector<std::string_view>& w, std::size_t count, const char* usage) {
  const std::size_t got = w.size() - 1;
  if (got != count) {
    fail(w[0], std::string("expected '") + usage + "', got " + std::to_string(got) +
                   (got == 1 ? " argument" : " arguments"));
  }
}

// A hexadecimal number, with or without 0x (CANopen codes and indices are always written in
// hex, so "2310" is 0x2310).
std::uint32_t parseHex(std::string_view command, const char* what, std::string_view text,
                       std::uint32_t max) {
  std::string_view digits = text;
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    digits.remove_prefix(2);
  }
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, 16);
  if (digits.empty() || ec == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    fail(command, std::string(what) + " '" + std::string(text) + "' is not a hexadecimal number");
  }
  if (ec == std::errc::result_out_of_range || value > max) {
    char limit[16];
    std::snprintf(limit, sizeof limit, "0x%X", max);
    fail(command, std::string(what) + " '" + std::string(text) + "' exceeds " + limit);
  }
  return static_cast<std::uint32_t>(value);
}

bool parseOnOff(std::string_view command, std::string_view text) {
  if (text == "on") return true;
  if (text == "off") return false;
  fail(command, "expected 'on' or 'off', got '" + std::string(text) + "'");
}

double parseReal(std::string_view command, const char* what, std::string_view text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    fail(command, std::string(what) + " '" + std::string(text) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    fail(command, std::string(what) + " '" + std::string(text) + "' is not finite");
  }
  return value;
}

}  // namespace

PlantCommand parsePlantCommand(std::string_view line) {
  const std::vector<std::string_view> w = split(line);
  if (w.empty())
    throw std::invalid_argument("empty command (commands: " + std::string(kCommandList) + ")");
  const std::string_view name = w[0];
  PlantCommand c;
  if (name == "fault") {
    expectArguments(w, 2, "fault JOINT CODE");
    c.kind = PlantCommand::Kind::Fault;
    c.target = w[1];
    c.code = static_cast<std::uint16_t>(parseHex(name, "CODE", w[2], 0xFFFF));
    if (c.code == 0) fail(name, "CODE 0 means 'no error': give a non-zero EMCY code");
  } else if (name == "heartbeat") {
    expectArguments(w, 2, "heartbeat stop|resume JOINT");
    if (w[1] == "stop") {
      c.kind = PlantCommand::Kind::HeartbeatStop;
    } else if (w[1] == "resume") {
      c.kind = PlantCommand::Kind::HeartbeatResume;
    } else {
      fail(name, "expected 'stop' or 'resume', got '" + std::string(w[1]) + "'");
    }
    c.target = w[2];
  } else if (name == "sdo-abort") {
    expectArguments(w, 3, "sdo-abort JOINT INDEX:SUB CODE");
    c.kind = PlantCommand::Kind::SdoAbort;
    c.target = w[1];
    const std::string_view object = w[2];
    const std::size_t colon = object.find(':');
    if (colon == std::string_view::npos) {
      fail(name, "INDEX:SUB '" + std::string(object) + "' has no ':SUB'");
    }
    c.index = static_cast<std::uint16_t>(parseHex(name, "INDEX", object.substr(0, colon), 0xFFFF));
    c.subIndex = static_cast<std::uint8_t>(parseHex(name, "SUB", object.substr(colon + 1), 0xFF));
    c.abortCode = parseHex(name, "CODE", w[3], 0xFFFFFFFF);
    if (c.abortCode == 0) fail(name, "CODE 0 is not an abort code");
  } else if (name == "saturate") {
    expectArguments(w, 2, "saturate WRIST on|off");
    c.kind = PlantCommand::Kind::Saturate;
    c.target = w[1];
    c.on = parseOnOff(name, w[2]);
  } else if (name == "ft-status") {
    expectArguments(w, 2, "ft-status WRIST WORD");
    c.kind = PlantCommand::Kind::FtStatus;
    c.target = w[1];
    c.code = static_cast<std::uint16_t>(parseHex(name, "WORD", w[2], 0xFFFF));
  } else if (name == "wrench") {
    expectArguments(w, 7, "wrench WRIST FX FY FZ TX TY TZ");
    c.kind = PlantCommand::Kind::SetWrench;
    c.target = w[1];
    static constexpr const char* kAxes[6] = {"FX", "FY", "FZ", "TX", "TY", "TZ"};
    for (std::size_t i = 0; i < 6; ++i) c.wrench[i] = parseReal(name, kAxes[i], w[i + 2]);
  } else if (name == "contact") {
    // contact WRIST off | contact WRIST X Y Z RADIUS STIFFNESS
    if (w.size() == 3 && w[2] == "off") {
      c.kind = PlantCommand::Kind::Contact;
      c.target = w[1];
      c.on = false;
    } else {
      expectArguments(w, 6, "contact WRIST X Y Z RADIUS STIFFNESS' or 'contact WRIST off");
      c.kind = PlantCommand::Kind::Contact;
      c.target = w[1];
      c.on = true;
      c.contact.center = {parseReal(name, "X", w[2]), parseReal(name, "Y", w[3]),
                          parseReal(name, "Z", w[4])};
      c.contact.radius = parseReal(name, "RADIUS", w[5]);
      c.contact.stiffness = parseReal(name, "STIFFNESS", w[6]);
      if (!(c.contact.radius > 0.0)) fail(name, "RADIUS must be > 0 m");
      if (!(c.contact.stiffness > 0.0)) fail(name, "STIFFNESS must be > 0 N/m");
    }
  } else if (name == "silence") {
    expectArguments(w, 2, "silence BUS on|off");
    c.kind = PlantCommand::Kind::Silence;
    c.target = w[1];
    c.on = parseOnOff(name, w[2]);
  } else if (name == "status") {
    expectArguments(w, 0, "status");
    c.kind = PlantCommand::Kind::Status;
  } else if (name == "quit") {
    expectArguments(w, 0, "quit");
    c.kind = PlantCommand::Kind::Quit;
  } else {
    throw std::invalid_argument("unknown command '" + std::string(name) +
                                "' (commands: " + kCommandList + ")");
  }
  return c;
}

std::string executePlantCommand(Plant& plant, const PlantCommand& c) {
  switch (c.kind) {
    case PlantCommand::Kind::Fault:
      plant.injectDriveFault(c.target, c.code);
      break;
    case PlantCommand::Kind::HeartbeatStop:
      plant.setHeartbeatStopped(c.target, true);
      break;
    case PlantCommand::Kind::HeartbeatResume:
      plant.setHeartbeatStopped(c.target, false);
      break;
    case PlantCommand::Kind::SdoAbort:
      plant.injectSdoAbort(c.target, c.index, c.subIndex, c.abortCode);
      break;
    case PlantCommand::Kind::Saturate:
      plant.setSensorSaturated(c.target, c.on);
      break;
    case PlantCommand::Kind::FtStatus:
      plant.setSensorStatusWord(c.target, c.code);
      break;
    case PlantCommand::Kind::SetWrench:
      plant.setSensorWrench(c.target, c.wrench);
      break;
    case PlantCommand::Kind::Silence:
      plant.setBusSilent(c.target, c.on);
      break;
    case PlantCommand::Kind::Contact:
      plant.setContactBody(c.target, c.on ? std::optional<ContactBody>(c.contact) : std::nullopt);
      break;
    case PlantCommand::Kind::Status:
      return "ok\n" + plant.status();
    case PlantCommand::Kind::Quit:
      break;
  }
  return "ok";
}

std::string handlePlantCommand(Plant& plant, std::string_view line, bool& quit) {
  try {
    const PlantCommand c = parsePlantCommand(line);
    std::string reply = executePlantCommand(plant, c);
    quit = quit || c.kind == PlantCommand::Kind::Quit;
    return reply;
  } catch (const std::invalid_argument& e) {
    return std::string("error: ") + e.what();
  } catch (const std::length_error& e) {
    return std::string("error: ") + e.what();
  }
}

}  // namespace mimetic::plant
