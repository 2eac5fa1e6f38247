#include "mimetic/firmware/daemon/daemon_shell.hpp"

#include <cstdarg>
#include <cstdio>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/supervisor/monitors.hpp"

namespace mimetic::firmware::daemon {

namespace {

// One report line, printf-style (the format checked by the compiler).
__attribute__((format(printf, 2, 3))) void line(std::string& out, const char* fmt, ...) {
  char buf[256];
  va_list args;
  va_start(args, fmt);
  // va_start above initialises args; the analyzer loses track of it through the variadic call.
  std::vsnprintf(buf, sizeof buf, fmt, args);  // NOLINT(clang-analyzer-valist.Uninitialized)
  va_end(args);
  out += buf;
  out += '\n';
}

}  // namespace

void DaemonShellBackend::describeRecorder(const Telemetry& t, std::string& out) {
  const RecorderStatus r = context_.recorder->status();
  if (t.recording) {
    line(out, "recording a demonstration: %u frames so far (%llu dropped)", r.frames,
         static_cast<unsigned long long>(t.recorderDrops));
  }
  if (r.saved > 0)
    line(out, "demonstrations saved: %u, newest %s (%u frames)", r.saved, r.lastFile.data(),
         r.lastFrames);
  if (r.error[0] != '\0') line(out, "last demonstration not saved: %s", r.error.data());
  if (r.cutFrames > 0)
    line(out, "frames cut beyond the demonstration length limit: %u", r.cutFrames);
}

DaemonShellBackend::DaemonShellBackend(rt::LatestValue<Telemetry>& telemetry, RequestRing& requests,
                                       rt::LatestValue<Decision>*, ShellContext context)
    : telemetry_(telemetry), requests_(requests), context_(std::move(context)) {
  values_ = std::make_unique<std::atomic<double>[]>(context_.gains.size());
  for (std::size_t i = 0; i < context_.gains.size(); ++i)
    values_[i] = context_.gains[i].defaultValue;
}

const Telemetry& DaemonShellBackend::latest() {
  telemetry_.readLatest(snapshot_, seq_);
  return snapshot_;
}

void DaemonShellBackend::describe(shell::Topic topic, std::string& out) {
  const Telemetry& t = latest();
  switch (topic) {
    case shell::Topic::Status:
      line(out, "mimeticd %s, tick %llu, state %s", version(),
           static_cast<unsigned long long>(t.tick), supervisor::toString(t.state));
      line(out, "drives %d, mocap frames %llu (age %.1f ms), usable markers %u, overruns %llu",
           t.drives, static_cast<unsigned long long>(t.mocapFrames), t.mocapAgeMs, t.markersUsable,
           static_cast<unsigned long long>(t.overruns));
      if (context_.recorder != nullptr) describeRecorder(t, out);
      break;
    case shell::Topic::State:
      line(out, "%s", supervisor::toString(t.state));
      break;
    case shell::Topic::Joints:
      for (int d = 0; d < t.drives && context_.can != nullptr; ++d) {
        line(out, "%-16s q %+8.4f rad  target %+8.4f rad  faults 0x%04x",
             context_.can->drives[static_cast<std::size_t>(d)].joint.c_str(),
             t.q[static_cast<std::size_t>(d)], t.target[static_cast<std::size_t>(d)],
             t.faultBits[static_cast<std::size_t>(d)]);
      }
      break;
    case shell::Topic::Markers:
      line(out, "frames %llu, newest %.1f ms old, usable %u of %zu",
           static_cast<unsigned long long>(t.mocapFrames), t.mocapAgeMs, t.markersUsable,
           context_.markers != nullptr ? context_.markers->markers.size() : std::size_t{0});
      break;
    case shell::Topic::Ft:
      for (int s = 0; s < 2; ++s) {
        const auto& w = t.wrench[static_cast<std::size_t>(s)];
        line(out, "%s wrist: F %+7.2f %+7.2f %+7.2f N  T %+6.3f %+6.3f %+6.3f Nm",
             s == 0 ? "right" : "left", w[0], w[1], w[2], w[3], w[4], w[5]);
      }
      break;
    case shell::Topic::Bus:
      if (context_.can != nullptr) {
        for (const auto& b : context_.can->buses)
          line(out, "bus %s on %s", b.name.c_str(), b.interface.c_str());
      }
      break;
    case shell::Topic::Faults: {
      int n = 0;
      for (int d = 0; d < t.drives && context_.can != nullptr; ++d) {
        if (t.faultBits[static_cast<std::size_t>(d)] == 0) continue;
        line(out, "drive %s: fault bits 0x%04x",
             context_.can->drives[static_cast<std::size_t>(d)].joint.c_str(),
             t.faultBits[static_cast<std::size_t>(d)]);
        ++n;
      }
      for (unsigned c = 0; c < 32; ++c) {
        if ((t.alarms & (1U << c)) == 0) continue;
        line(out, "alarm %s", supervisor::toString(static_cast<supervisor::AlarmCode>(c)));
        ++n;
      }
      if (n == 0) line(out, "no faults");
      break;
    }
    case shell::Topic::Loop:
      out += context_.loopReport ? context_.loopReport() : std::string("no loop statistics\n");
      break;
    case shell::Topic::Primitives:
      for (std::size_t i = 0; i < context_.primitives.size(); ++i) {
        line(out, "%2zu %s", i, context_.primitives[i].c_str());
      }
      for (const std::string& s : context_.interactions) line(out, "interaction %s", s.c_str());
      break;
    case shell::Topic::Recognize:
      line(out, "performing %s (%.2f s), hand springs %.2f %.2f, contact force %.1f N",
           t.playing >= 0 && t.playing < static_cast<int>(context_.primitives.size())
               ? context_.primitives[static_cast<std::size_t>(t.playing)].c_str()
               : "nothing",
           t.playTime, t.delta[0], t.delta[1], t.contactForce);
      break;
  }
}

void DaemonShellBackend::gains(std::vector<shell::GainInfo>& out) {
  out.clear();
  for (std::size_t i = 0; i < context_.gains.size(); ++i) {
    const GainSpec& g = context_.gains[i];
    out.push_back({g.name, g.unit, g.min, g.max, values_[i]});
  }
}

shell::ActionResult DaemonShellBackend::setGain(std::string_view name, double value) {
  for (std::size_t i = 0; i < context_.gains.size(); ++i) {
    if (context_.gains[i].name != name) continue;
    values_[i] = value;
    OperatorRequest r;
    r.kind = OperatorRequest::Kind::SetGain;
    for (const GainName& g : kGainNames) {
      if (g.name == name) r.gain = g.id;  // the config admits only these names
    }
    r.value = value;
    r.armed = true;
    return push(r, "gain");
  }
  return shell::ActionResult::failure("no such gain");
}

std::vector<double> DaemonShellBackend::gainValues() const {
  std::vector<double> v;
  for (std::size_t i = 0; i < context_.gains.size(); ++i) v.push_back(values_[i]);
  return v;
}

shell::ActionResult DaemonShellBackend::push(const OperatorRequest& r, const char* what) {
  if (!requests_.tryPush(r))
    return shell::ActionResult::failure("the loop's request queue is full");
  return shell::ActionResult::success(std::string(what) + " requested");
}

shell::ActionResult DaemonShellBackend::setMode(shell::Mode mode) {
  OperatorRequest r;
  r.kind = OperatorRequest::Kind::Mode;
  r.armed = true;  // the shell only calls this when armed
  switch (mode) {
    case shell::Mode::Imitation:
      r.modeEvent = supervisor::EventType::RequestImitation;
      break;
    case shell::Mode::Interaction:
      r.modeEvent = supervisor::EventType::RequestInteraction;
      break;
    case shell::Mode::Teaching:
      r.modeEvent = supervisor::EventType::RequestTeaching;
      break;
    case shell::Mode::Idle:
      r.modeEvent = supervisor::EventType::RequestIdle;
      break;
  }
  return push(r, "mode change");
}

shell::ActionResult DaemonShellBackend::estop() {
  OperatorRequest r;
  r.kind = OperatorRequest::Kind::Estop;
  return push(r, "emergency stop");
}

shell::ActionResult DaemonShellBackend::reset() {
  OperatorRequest r;
  r.kind = OperatorRequest::Kind::Reset;
  r.armed = true;
  return push(r, "reset");
}

shell::ActionResult DaemonShellBackend::recordStart() {
  if (context_.recorder == nullptr)
    return shell::ActionResult::failure("this mimeticd has no demonstration recorder");
  const Telemetry& t = latest();
  if (t.state != supervisor::State::Teaching) {
    return shell::ActionResult::failure(std::string("demonstrations are recorded in Teaching, the "
                                                    "robot is in ") +
                                        supervisor::toString(t.state) + " (mode teaching first)");
  }
  if (t.recording) return shell::ActionResult::failure("already recording");
  OperatorRequest r;
  r.kind = OperatorRequest::Kind::RecordStart;
  r.armed = true;
  shell::ActionResult pushed = push(r, "recording");
  if (!pushed.ok) return pushed;
  return shell::ActionResult::success("recording " + context_.recorder->nextFileName());
}

shell::ActionResult DaemonShellBackend::recordStop() {
  if (context_.recorder == nullptr)
    return shell::ActionResult::failure("this mimeticd has no demonstration recorder");
  if (!latest().recording) return shell::ActionResult::failure("not recording");
  OperatorRequest r;
  r.kind = OperatorRequest::Kind::RecordStop;
  shell::ActionResult pushed = push(r, "recording stop");
  if (!pushed.ok) return pushed;
  return shell::ActionResult::success("recording stopped; saving " +
                                      context_.recorder->nextFileName() + " (see status)");
}

}  // namespace mimetic::firmware::daemon
