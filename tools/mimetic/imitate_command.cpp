// `mimetic imitate CLIP --robot ROBOT.yaml -o DIR`: direct marker control with balancing over a
// recording at 2 ms (sec. 3), written as a CSV of targets and robot points, PNG plots like the
// paper's Figs. 15-16 (measured marker vs robot point, per axis), and a summary table.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/mocap/recording.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "plot.hpp"

namespace mimetic::cli {

namespace {

struct ImitateArgs {
  std::string clip;
  std::string robot = "config/robots/default.yaml";
  std::string output = "out/imitation";
  std::string markerSet = mocap::defaultMarkerSetPath();
  double dropout = 0.0;
  double seconds = 0.0;
  std::string asf;
};

void writeCsv(const ImitationResult& r, const RobotModel& robot, const std::string& path) {
  std::string text = "time_s";
  for (const std::string& m : r.markerNames) {
    for (const char* kind : {"target", "robot"}) {
      for (const char* axis : {"x", "y", "z"}) text += "," + m + "_" + kind + "_" + axis + "_m";
    }
  }
  for (const Coordinate& c : robot.coordinates) text += "," + c.name + "_rad";
  text += ",cog_x_m,cog_y_m,cog_target_x_m,cog_target_y_m\n";
  char buf[64];
  for (const ImitationSample& s : r.samples) {
    std::snprintf(buf, sizeof buf, "%.4f", s.time);
    text += buf;
    for (Eigen::Index i = 0; i < s.target.cols(); ++i) {
      for (const Eigen::Matrix3Xd* m : {&s.target, &s.robot}) {
        for (int a = 0; a < 3; ++a) {
          const double v = (*m)(a, i);
          std::snprintf(buf, sizeof buf, std::isfinite(v) ? ",%.5f" : ",", v);
          text += buf;
        }
      }
    }
    for (Eigen::Index j = 0; j < s.q.size(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.5f", s.q[j]);
      text += buf;
    }
    std::snprintf(buf, sizeof buf, ",%.5f,%.5f,%.5f,%.5f\n", s.cog.x(), s.cog.y(), s.cogTarget.x(),
                  s.cogTarget.y());
    text += buf;
  }
  writeFileAtomically(path, text);
}

void run(const ImitateArgs& a) {
  const RobotModel robot = loadRobot(a.robot);
  const mocap::MarkerSet set = mocap::loadMarkerSet(a.markerSet);
  mocap::RecordingOptions ro;
  ro.asfPath = a.asf;
  const mocap::MarkerSequence raw = mocap::readRecording(a.clip, set, ro);
  mocap::MarkerSequence seq = mocap::applyMapping(raw, set, mocap::mapLabels(set, raw.labels));
  if (a.seconds > 0.0) seq.keepFirstFrames(static_cast<int>(a.seconds * seq.rateHz));
  ImitationOptions options;
  options.dropout = a.dropout;
  const ImitationResult r = imitate(robot, seq, set, options);

  std::filesystem::create_directories(a.output);
  const std::string csv = a.output + "/imitation.csv";
  writeCsv(r, robot, csv);
  std::string plots;
  for (const char* marker :
       {"r_wrist_a", "r_wrist_b"}) {  // the paper's markers 1 and 2 on the right wrist
    const std::string png = a.output + "/marker_" + marker + ".png";
    if (plotMarkerTracking(csv, marker, png,
                           std::string("Right wrist marker ") + marker + " (cf. Figs. 15-16)")) {
      plots += " " + png;
    }
  }

  std::string summary;
  char line[256];
  std::snprintf(line, sizeof line,
                "imitation of %s by %s: %.1f s, %d ticks of %.0f ms, scale %.3f\n", a.clip.c_str(),
                robot.name.c_str(), r.ticks * options.dt, r.ticks, 1e3 * options.dt,
                r.retargeting.scale);
  summary += line;
  summary += "marker         RMS [cm]\n";
  for (std::size_t i = 0; i < r.markerNames.size(); ++i) {
    std::snprintf(line, sizeof line, "  %-12s %6.1f\n", r.markerNames[i].c_str(),
                  100 * r.markerRms[i]);
    summary += line;
  }
  double margin = 1e9;
  std::string closest;
  for (std::size_t u = 0; u < robot.upperBody.size(); ++u) {
    if (r.jointMargin[u] < margin) {
      margin = r.jointMargin[u];
      closest = robot.coordinates[static_cast<std::size_t>(robot.upperBody[u])].name;
    }
  }
  std::snprintf(line, sizeof line, "closest joint limit: %.3f rad (%s)\n", margin, closest.c_str());
  summary += line;
  std::snprintf(line, sizeof line,
                "COG: at most %.1f mm from its target; soles moved at most %.1e m\n",
                1e3 * r.worstCogDeviation, r.worstSoleDrift);
  summary += line;
  std::snprintf(
      line, sizeof line,
      "ticks velocity-limited %d, base request clamped %d, base motion held at a leg limit %d, "
      "step refused %d, no markers %d\n",
      r.velocityLimitedTicks, r.balanceClampedTicks, r.balanceBaseDroppedTicks,
      r.balanceRefusedTicks, r.noMarkerTicks);
  summary += line;
  summary += std::string("state finite: ") + (r.finite ? "yes" : "NO") + "\n";
  summary += "wrote " + csv + plots + "\n";
  writeFileAtomically(a.output + "/summary.txt", summary);
  std::fputs(summary.c_str(), stdout);
  if (!r.finite) throw std::runtime_error("the imitation produced non-finite robot states");
}

}  // namespace

void addImitateCommand(CLI::App& app) {
  auto args = std::make_shared<ImitateArgs>();
  CLI::App* cmd =
      app.add_subcommand("imitate", "Direct marker control + balancing over a recording (sec. 3)");
  cmd->add_option("clip", args->clip, "C3D, TRC, AMC file or synthetic:MOTION[:SEED]")->required();
  cmd->add_option("--robot", args->robot, "robot YAML")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "output folder")->capture_default_str();
  cmd->add_option("--markers", args->markerSet, "marker set YAML")->capture_default_str();
  cmd->add_option("--dropout", args->dropout, "fraction of marker samples hidden at random")
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--seconds", args->seconds, "imitate only the first seconds of the clip");
  cmd->add_option("--asf", args->asf, "skeleton for an AMC clip");
  cmd->callback([args] { run(*args); });
}

}  // namespace mimetic::cli
