#include "mimetic/hal/canopen/bus_boot.hpp"

#include <chrono>
#include <cstdio>
#include <system_error>
#include <thread>

#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/sdo.hpp"

namespace mimetic::hal::canopen {

namespace {

enum class Phase : std::uint8_t { WaitBootUp, Configure, WaitOperational, Done };

struct NodeBoot {
  BootBus* bus = nullptr;
  const BootNode* node = nullptr;
  std::vector<SdoStep> steps;
  std::size_t step = 0;
  SdoTransaction sdo;
  Phase phase = Phase::WaitBootUp;
  std::uint64_t phaseStartNs = 0;
};

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::WaitBootUp:
      return "waiting for boot-up";
    case Phase::Configure:
      return "SDO configuration";
    case Phase::WaitOperational:
      return "waiting for Operational";
    case Phase::Done:
      return "done";
  }
  return "?";
}

std::string hex(std::uint32_t value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, value);
  return buf;
}

std::string who(const NodeBoot& n) {
  return n.bus->name + ": " + n.node->name + " (node " + std::to_string(n.node->node) + ")";
}

void send(const NodeBoot& n, const can::CanFrame& frame, const char* what) {
  std::error_code ec;
  if (!n.bus->channel->send(frame, ec)) {
    throw BootError(who(n) + ": cannot send " + what + ": " + ec.message());
  }
}

void startStep(NodeBoot& n, const BootTiming& timing, std::uint64_t now) {
  const SdoStep& s = n.steps[n.step];
  SdoRequest r;
  r.access =
      s.access == SdoStep::Access::Write ? SdoRequest::Access::Write : SdoRequest::Access::Read;
  r.node = n.node->node;
  r.index = s.index;
  r.subIndex = s.subIndex;
  r.size = s.size;
  r.value = s.value;
  send(n, n.sdo.start(r, now, timing.sdoTimeoutNs), "an SDO request");
}

// Advances a node whose SDO transfer finished; throws on a failed one.
void finishStep(NodeBoot& n, const BootTiming& timing, std::uint64_t now) {
  const SdoStep& s = n.steps[n.step];
  const std::string step = "configuring '" + std::string(s.what) + "': ";
  switch (n.sdo.state()) {
    case SdoTransaction::State::Done:
      if (s.access == SdoStep::Access::ReadVerify && n.sdo.value() != s.value) {
        throw BootError(who(n) + ": " + step + "read " + hex(s.index, 4) + ":" +
                        hex(s.subIndex, 2).substr(2) + " = " + std::to_string(n.sdo.value()) +
                        ", expected " + std::to_string(s.value) +
                        " (the drive did not accept the setting)");
      }
      break;
    case SdoTransaction::State::TimedOut: {
      std::error_code ec;
      n.bus->channel->send(n.sdo.abortFrame(), ec);  // tell the server; best effort
      throw BootError(who(n) + ": " + step + n.sdo.describe());
    }
    default:
      throw BootError(who(n) + ": " + step + n.sdo.describe());
  }
  if (++n.step < n.steps.size()) {
    startStep(n, timing, now);
  } else {
    n.phase = Phase::WaitOperational;
    n.phaseStartNs = now;
    send(n, nmtFrame(NmtCommand::Start, n.node->node), "NMT start");
  }
}

void onFrame(std::vector<NodeBoot>& nodes, const BootBus& bus, const can::CanFrame& frame,
             const BootTiming& timing, std::uint64_t now) {
  const CobId cob = classifyCobId(frame.extended ? 0xFFFFFFFFu : frame.id);
  for (NodeBoot& n : nodes) {
    if (n.bus != &bus || n.node->node != cob.node) continue;
    if (cob.kind == CobKind::Heartbeat) {
      Heartbeat hb;
      if (decodeHeartbeat(frame, hb) != FrameStatus::Ok) return;
      if (n.phase == Phase::WaitBootUp && hb.state == NmtState::BootUp) {
        n.phase = Phase::Configure;
        n.phaseStartNs = now;
        startStep(n, timing, now);
      } else if (n.phase == Phase::WaitOperational && hb.state == NmtState::Operational) {
        n.phase = Phase::Done;
      } else if (n.phase != Phase::WaitBootUp && hb.state == NmtState::BootUp) {
        throw BootError(who(n) + ": the drive rebooted during its configuration (boot-up " +
                        "message during " + phaseName(n.phase) + ")");
      }
    } else if (cob.kind == CobKind::SdoTx && n.phase == Phase::Configure) {
      if (n.sdo.onFrame(frame) != SdoTransaction::State::Waiting) finishStep(n, timing, now);
    }
    return;
  }
}

void checkDeadlines(std::vector<NodeBoot>& nodes, const BootTiming& timing, std::uint64_t now) {
  std::string missing;
  for (NodeBoot& n : nodes) {
    if (n.phase == Phase::Configure) {
      if (n.sdo.poll(now) == SdoTransaction::State::TimedOut) finishStep(n, timing, now);
    } else if (n.phase == Phase::WaitBootUp && now - n.phaseStartNs > timing.bootUpTimeoutNs) {
      missing += (missing.empty() ? "" : ", ") + who(n);
    } else if (n.phase == Phase::WaitOperational &&
               now - n.phaseStartNs > timing.operationalTimeoutNs) {
      throw BootError(who(n) + ": no heartbeat reporting Operational within " +
                      std::to_string(timing.operationalTimeoutNs / 1'000'000) +
                      " ms after NMT start");
    }
  }
  if (!missing.empty()) {
    throw BootError("no boot-up message within " +
                    std::to_string(timing.bootUpTimeoutNs / 1'000'000) +
                    " ms after NMT reset communication from " + missing +
                    ": check power, wiring, node ids and bit rate");
  }
}

}  // namespace

BootClock systemBootClock() {
  BootClock c;
  c.now = [] {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
  };
  c.idle = [] { std::this_thread::sleep_for(std::chrono::microseconds(100)); };
  return c;
}

void bootDrives(std::span<BootBus> buses, const CspDriveSettings& settings,
                const BootTiming& timing, const BootClock& clock) {
  std::vector<NodeBoot> nodes;
  const auto log = [&](const std::string& line) {
    if (clock.log) clock.log(line);
  };
  for (BootBus& bus : buses) {
    if (bus.channel == nullptr) throw BootError(bus.name + ": no channel");
    for (const BootNode& node : bus.nodes) {
      NodeBoot n;
      n.bus = &bus;
      n.node = &node;
      CspDriveSettings s = settings;
      s.node = node.node;
      n.steps = cspConfigurationSequence(s);
      nodes.push_back(std::move(n));
    }
  }
  // Drop what the buses hold from before (old heartbeats would look like boot-ups otherwise).
  for (BootBus& bus : buses) {
    can::CanFrame f;
    std::error_code ec;
    while (bus.channel->receive(f, ec)) {
    }
  }
  const std::uint64_t start = clock.now();
  for (NodeBoot& n : nodes) {
    n.phaseStartNs = start;
    send(n, nmtFrame(NmtCommand::ResetCommunication, n.node->node), "NMT reset communication");
  }
  log("NMT reset communication sent to " + std::to_string(nodes.size()) + " drives");

  for (;;) {
    bool any = false;
    for (BootBus& bus : buses) {
      can::CanFrame f;
      std::error_code ec;
      while (bus.channel->receive(f, ec)) {
        any = true;
        onFrame(nodes, bus, f, timing, clock.now());
      }
      if (ec && ec != std::errc::operation_would_block) {
        throw BootError(bus.name + ": receive failed: " + ec.message());
      }
    }
    checkDeadlines(nodes, timing, clock.now());
    bool done = true;
    for (const NodeBoot& n : nodes) done = done && n.phase == Phase::Done;
    if (done) break;
    if (!any) clock.idle();
  }
  log("all " + std::to_string(nodes.size()) + " drives configured for CSP and Operational (" +
      std::to_string((clock.now() - start) / 1'000'000) + " ms)");
}

}  // namespace mimetic::hal::canopen
