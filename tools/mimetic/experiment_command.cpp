// `mimetic experiment high-five -o DIR`: the contact experiment of sec. 6.4 with the pictures of
// the paper: Fig. 10 (the bounded stiffness, its local and secant stiffness and damping), Fig. 19
// (the elbow under a slowly growing external torque, tanh against a linear spring), Fig. 21
// (delta over time), Fig. 22 (the distances between corresponding hands) and Fig. 23 (the
// robot's and the partner's right palm). CSVs beside the PNGs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "experiment_command.hpp"

#include "mimetic/control/impedance.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/virtual_session.hpp"
#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "plot.hpp"

namespace mimetic::cli {
namespace {

struct ExperimentArgs {
  std::string robot = "config/robots/default.yaml";
  std::string output = "out/high_five";
  std::vector<double> offset = {0.0, 0.0, 0.0};
  double speed = 1.0;
  bool noReshape = false;
};

/// v with `decimals` digits after the point.
std::string num(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// Fig. 10: tau_k, its local and secant stiffness and the damping of eq. 8, over dq, for the
/// paper's elbow (s0 = 100 Nm/rad, tau_max = 10 Nm, M_I = 1).
void writeStiffness(const std::string& dir) {
  std::string csv =
      "dq_rad,tau_k_Nm,tau_linear_Nm,local_stiffness_Nm_per_rad,secant_stiffness_Nm_per_rad,"
      "damping_local_Nms_per_rad,damping_secant_Nms_per_rad\n";
  for (int i = -100; i <= 100; ++i) {
    const double dq = 0.005 * i;
    const BoundedSpring b = boundedSpring(100.0, 10.0, dq);
    csv += num(dq, 4) + "," + num(b.torque, 5) + "," + num(100.0 * dq, 5) + "," + num(b.local, 5) +
           "," + num(b.secant, 5) + "," + num(2.0 * 0.7 * std::sqrt(b.local), 5) + "," +
           num(2.0 * 0.7 * std::sqrt(b.secant), 5) + "\n";
  }
  const std::string path = dir + "/fig10_stiffness.csv";
  writeFileAtomically(path, csv);
  plotPanels(path, dir + "/fig10_stiffness.png",
             "Fig. 10: bounded stiffness (s0 = 100 Nm/rad, tau_max = 10 Nm)", "dq_rad",
             "deviation [rad]",
             {{"torque [Nm]",
               {{"tau_k_Nm", "tau_k (eq. 7)", "lines"}, {"tau_linear_Nm", "linear", "lines dt 2"}}},
              {"stiffness [Nm/rad]",
               {{"local_stiffness_Nm_per_rad", "local d tau/d dq", "lines"},
                {"secant_stiffness_Nm_per_rad", "secant tau/dq", "lines dt 2"}}},
              {"damping [Nms/rad]",
               {{"damping_local_Nms_per_rad", "eq. 8 (local)", "lines"},
                {"damping_secant_Nms_per_rad", "secant", "lines dt 2"}}}});
}

/// Fig. 19: the elbow of the paper alone under tau_ext growing 1 Nm/s, tanh vs linear spring.
void writeElbowRamp(const RobotModel& base, const std::string& dir) {
  std::string csv = "time_s,tau_ext_Nm,tau_k_tanh_Nm,tau_k_linear_Nm,dq_tanh_rad,dq_linear_rad\n";
  const int elbow = base.coordinateIndex("r_elbow_p");
  if (elbow < 0) return;  // another robot: no elbow of that name, no Fig. 19
  std::vector<std::unique_ptr<RobotModel>> models;
  std::vector<std::unique_ptr<JointImpedanceController>> controllers;
  for (double tauMax : {10.0, 1e9}) {
    auto m = std::make_unique<RobotModel>(base);
    m->impedance.joint.assign(static_cast<std::size_t>(m->nq()), JointImpedance{});
    m->impedance.joint[static_cast<std::size_t>(elbow)] = {100.0, tauMax, 1.0};
    m->impedance.maxDeviation = 3.0;
    controllers.push_back(std::make_unique<JointImpedanceController>(*m, std::vector<int>{elbow}));
    models.push_back(std::move(m));
  }
  Eigen::VectorXd q = base.home, z = Eigen::VectorXd::Zero(base.nq()), tau = z;
  Eigen::VectorXd qc[2] = {q, q}, qcd[2] = {q, q};
  for (int k = 0; k * 0.002 < 30.0; ++k) {
    tau[elbow] = k * 0.002;
    for (int c = 0; c < 2; ++c)
      controllers[static_cast<std::size_t>(c)]->update(q, z, tau, 0.002, qc[c], qcd[c]);
    if (k % 10 != 0) continue;
    csv += num(k * 0.002, 3) + "," + num(tau[elbow], 4) + "," +
           num(controllers[0]->stiffnessTorque()(0), 4) + "," +
           num(controllers[1]->stiffnessTorque()(0), 4) + "," +
           num(controllers[0]->deviation()(0), 5) + "," + num(controllers[1]->deviation()(0), 5) +
           "\n";
  }
  const std::string path = dir + "/fig19_elbow.csv";
  writeFileAtomically(path, csv);
  plotPanels(path, dir + "/fig19_elbow.png",
             "Fig. 19: elbow under a slowly growing external torque", "time_s", "time [s]",
             {{"torque [Nm]",
               {{"tau_ext_Nm", "tau_ext", "lines dt 3"},
                {"tau_k_tanh_Nm", "stiffness torque, tanh", "lines"},
                {"tau_k_linear_Nm", "stiffness torque, linear", "lines dt 2"}}},
              {"deviation [rad]",
               {{"dq_tanh_rad", "tanh", "lines"}, {"dq_linear_rad", "linear", "lines dt 2"}}}});
}

void run(const ExperimentArgs& a) {
  const RobotModel robot = loadRobot(a.robot);
  const mocap::MarkerSet set = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  std::filesystem::create_directories(a.output);
  writeStiffness(a.output);
  writeElbowRamp(robot, a.output);

  const HighFiveSession session(robot, set);
  HighFiveTrial trial;
  trial.partnerOffset = Eigen::Vector3d(a.offset[0], a.offset[1], a.offset[2]);
  trial.partnerSpeed = a.speed;
  trial.reshape = !a.noReshape;
  trial.recordSamples = true;
  const HighFiveResult r = session.run(trial);
  std::string csv =
      "time_s,delta,expected_distance_m,right_distance_m,left_distance_m,wrist_distance_m,"
      "force_N,robot_x_m,robot_y_m,robot_z_m,partner_x_m,partner_y_m,partner_z_m\n";
  for (std::size_t k = 0; k < r.samples.size(); k += 5) {  // every 10 ms, the mocap rate
    const HighFiveSample& s = r.samples[k];
    csv += num(s.t, 3) + "," + num(s.delta, 4) + "," + num(s.expectedDistance, 4) + "," +
           num(s.distance, 4) + "," + num(s.leftDistance, 4) + "," + num(s.wristDistance, 4) + "," +
           num(s.force, 3);
    for (int i = 0; i < 3; ++i) csv += "," + num(s.robotPalm[i], 4);
    for (int i = 0; i < 3; ++i) csv += "," + num(s.partnerPalm[i], 4);
    csv += "\n";
  }
  const std::string path = a.output + "/high_five.csv";
  writeFileAtomically(path, csv);
  plotPanels(path, a.output + "/fig21_delta.png", "Fig. 21: hand-spring weight delta", "time_s",
             "time [s]",
             {{"delta", {{"delta", "delta_r", "lines"}}},
              {"distance [m]", {{"expected_distance_m", "expected d_r (learned)", "lines dt 2"}}}});
  plotPanels(path, a.output + "/fig22_hand_distances.png",
             "Fig. 22: distance between corresponding hands", "time_s", "time [s]",
             {{"distance [m]",
               {{"right_distance_m", "right palms", "lines"},
                {"left_distance_m", "left palms", "lines dt 2"},
                {"wrist_distance_m", "right wrist markers", "lines dt 3"}}},
              {"contact force [N]", {{"force_N", "right palm", "lines"}}}});
  std::vector<Panel> hands;
  for (const char* axis : {"x", "y", "z"}) {
    hands.push_back(
        {std::string(axis) + " [m]",
         {{std::string("robot_") + axis + "_m", "robot right palm", "lines"},
          {std::string("partner_") + axis + "_m", "partner right palm", "lines dt 2"}}});
  }
  plotPanels(path, a.output + "/fig23_hand_trajectory.png", "Fig. 23: right hand trajectories",
             "time_s", "time [s]", hands);
  std::printf("high five (%s), partner offset (%.2f, %.2f, %.2f) m, speed %.2f:\n",
              trial.reshape ? "reshaping" : "plain following", a.offset[0], a.offset[1],
              a.offset[2], a.speed);
  std::printf("  palms touched: %s; closest palms %.3f m, wrist markers %.3f m\n",
              r.touched ? "yes" : "no", r.closestPalmDistance, r.closestWristDistance);
  std::printf(
      "  peak contact force %.1f N; max delta %.2f; worst joint rate %.0f %% of its limit\n",
      r.peakForce, r.maxDelta, 100.0 * r.worstVelocityRatio);
  std::printf(
      "wrote %s/{fig10_stiffness,fig19_elbow,fig21_delta,fig22_hand_distances,"
      "fig23_hand_trajectory}.png and their CSVs\n",
      a.output.c_str());
}

}  // namespace

void addExperimentCommand(CLI::App& app) {
  CLI::App* exp = app.add_subcommand("experiment", "The paper's experiments, with their figures");
  exp->require_subcommand(1);
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = exp->add_subcommand(
      "high-five", "Right Hand High Five against a simulated partner (sec. 5, 6.4; Figs. 10-23)");
  cmd->add_option("--robot", args->robot, "robot YAML")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "output folder")->capture_default_str();
  cmd->add_option("--offset", args->offset, "partner offset from where the motion was learned [m]")
      ->expected(3);
  cmd->add_option("--speed", args->speed, "partner timing factor")->check(CLI::Range(0.5, 2.0));
  cmd->add_flag("--no-reshape", args->noReshape, "plain marker following (Fig. 20)");
  cmd->callback([args] { run(*args); });

  // The experiment of sec. 6.4: the firmware meets a simulated partner for 17 minutes.
  struct InteractionArgs {
    std::string config = MIMETIC_SOURCE_DIR "/config/mimeticd.yaml";
    firmware::daemon::VirtualSessionOptions options;
  };
  auto ia = std::make_shared<InteractionArgs>();
  ia->options.outDir = "out/interaction";
  CLI::App* inter = exp->add_subcommand(
      "interaction",
      "Mimetic communication with a simulated partner, the firmware in virtual time (sec. 6.4: "
      "134 interactions in 17 minutes)");
  inter->add_option("--config", ia->config, "mimeticd configuration")->capture_default_str();
  inter->add_option("--minutes", ia->options.minutes, "simulated minutes")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  inter->add_option("--seed", ia->options.seed, "the partner's seed")->capture_default_str();
  inter->add_flag("--shortcuts", ia->options.shortcuts,
                  "chain interactions without returning home (short-cut connections)");
  inter->add_option("-o,--output", ia->options.outDir, "output folder")->capture_default_str();
  inter->add_flag("--cold-ticks", ia->options.coldTicks,
                  "every tick starts with cold caches and TLB: the firmware compute reported is "
                  "the worst case that noise makes of a tick (for measuring its memory footprint)");
  inter->add_flag("-v,--verbose", ia->options.verbose,
                  "the symbolic layer's decisions per interaction");
  inter->callback([ia] {
    const firmware::daemon::DaemonConfig config = firmware::daemon::loadDaemonConfig(ia->config);
    const firmware::daemon::SessionReport r =
        firmware::daemon::runVirtualSession(config, ia->options);
    if (r.interactions == 0) throw std::runtime_error("the partner completed no interaction");
  });
}

}  // namespace mimetic::cli
