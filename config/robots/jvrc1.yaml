# JVRC-1 with a marker layout of ours, for testing against a URDF we did not write.
# Schema: config/robots/README.md. URDF frames: x forward, y left, z up; every joint origin has
# zero rpy, so all link frames are world-aligned at the zero configuration (standing, arms down).
# Zero-configuration heights above PELVIS_S: ankle axes -0.746, shoulders 0.522, elbows 0.217,
# wrists -0.022, neck 0.645. At zero configuration the thumbs point to the body (+y on the right).
schema: mimetic-robot/1          # schema id, exact string
name: jvrc1                      # robot name, for messages
urdf: "@data/robots/jvrc1.urdf"  # URDF in the shared data folder (@data/), not copied into the repo
base_link: base_link             # floating-base link h_b (eq. 1); the URDF root (fixed joint `waist` to PELVIS_S)

# Named joint groups. The fingers are driven by R_UTHUMB / L_UTHUMB alone: the other 5 finger
# joints per hand are <mimic> joints of it and so may be in no group.
joint_groups:
  waist: [WAIST_Y, WAIST_P, WAIST_R]                          # trunk yaw, pitch, roll
  head: [NECK_Y, NECK_R, NECK_P]                              # neck yaw, roll, pitch (URDF chain order)
  right_arm: [R_SHOULDER_P, R_SHOULDER_R, R_SHOULDER_Y, R_ELBOW_P, R_ELBOW_Y, R_WRIST_R, R_WRIST_Y]  # shoulder to wrist
  left_arm: [L_SHOULDER_P, L_SHOULDER_R, L_SHOULDER_Y, L_ELBOW_P, L_ELBOW_Y, L_WRIST_R, L_WRIST_Y]   # shoulder to wrist
  right_leg: [R_HIP_P, R_HIP_R, R_HIP_Y, R_KNEE, R_ANKLE_R, R_ANKLE_P]                              # hip to ankle
  left_leg: [L_HIP_P, L_HIP_R, L_HIP_Y, L_KNEE, L_ANKLE_R, L_ANKLE_P]                               # hip to ankle
  right_hand: [R_UTHUMB]          # the only non-mimic finger joint (not controlled)
  left_hand: [L_UTHUMB]           # the only non-mimic finger joint (not controlled)
  # no toes: JVRC-1 has none

controlled_groups: [waist, head, right_arm, left_arm, right_leg, left_leg]  # commanded by the firmware (32 joints)
upper_body_groups: [waist, head, right_arm, left_arm]   # driven by marker control (sec. 3.1), 20 joints
# Sole frames: the URDF has no frame on the sole. r_ankle and rfsensor (and l_ankle/lfsensor) both
# sit at the R_ANKLE_P_S origin (xyz 0 0 0), i.e. on the ankle axes, so they are equally near the
# sole (about 0.1 m below; the URDF gives only meshes). We take r_ankle/l_ankle: the URDF's own
# virtual foot frames; rfsensor/lfsensor are the foot F/T sensor frames, kept for the wrenches.
legs:                             # balancing (sec. 3.2): group name and sole frame per leg
  right: {group: right_leg, sole_link: r_ankle}
  left:  {group: left_leg,  sole_link: l_ankle}

# Upper-body markers (paper Fig. 12): robot point r_i(q, h_b) of each virtual spring (eq. 3), as
# an offset in the link frame. Order is the marker index. The URDF has only meshes, so the
# offsets are estimates of the surface from the joint positions and link COMs (shoulders 0.24 m
# off the mid-plane, cameras 0.1 m ahead of the neck).
markers:
  - {name: head_lf,     link: NECK_P_S,       offset_m: [0.11, 0.07, 0.12],     stiffness_N_per_m: 1000}  # left temple
  - {name: head_rf,     link: NECK_P_S,       offset_m: [0.11, -0.07, 0.12],    stiffness_N_per_m: 1000}  # right temple
  - {name: head_lb,     link: NECK_P_S,       offset_m: [-0.09, 0.07, 0.12],    stiffness_N_per_m: 1000}  # left back of the head
  - {name: head_rb,     link: NECK_P_S,       offset_m: [-0.09, -0.07, 0.12],   stiffness_N_per_m: 1000}  # right back of the head
  - {name: chest,       link: WAIST_R_S,      offset_m: [0.12, 0.0, 0.25],      stiffness_N_per_m: 1000}  # sternum (upper torso moves with all 3 waist joints)
  - {name: back,        link: WAIST_R_S,      offset_m: [-0.12, 0.0, 0.28],     stiffness_N_per_m: 1000}  # between the shoulder blades
  - {name: r_shoulder,  link: WAIST_R_S,      offset_m: [0.0, -0.24, 0.39],     stiffness_N_per_m: 1000}  # acromion: above the shoulder joints, moves with the trunk
  - {name: l_shoulder,  link: WAIST_R_S,      offset_m: [0.0, 0.24, 0.39],      stiffness_N_per_m: 1000}
  - {name: r_upper_arm, link: R_SHOULDER_Y_S, offset_m: [0.0, -0.06, -0.15],    stiffness_N_per_m: 1000}  # lateral upper arm, mid-way (elbow at z -0.305)
  - {name: l_upper_arm, link: L_SHOULDER_Y_S, offset_m: [0.0, 0.06, -0.15],     stiffness_N_per_m: 1000}
  - {name: r_elbow,     link: R_SHOULDER_Y_S, offset_m: [0.004, -0.06, -0.30],  stiffness_N_per_m: 1000}  # lateral epicondyle, on the elbow axis
  - {name: l_elbow,     link: L_SHOULDER_Y_S, offset_m: [0.004, 0.06, -0.30],   stiffness_N_per_m: 1000}
  - {name: r_forearm,   link: R_ELBOW_P_S,    offset_m: [-0.01, -0.05, -0.10],  stiffness_N_per_m: 1000}  # lateral forearm (wrist at z -0.239)
  - {name: l_forearm,   link: L_ELBOW_P_S,    offset_m: [-0.01, 0.05, -0.10],   stiffness_N_per_m: 1000}
  # Wrist markers on the link after the forearm twist R_ELBOW_Y (which sits at the wrist), 2 cm
  # above the wrist centre; radial = thumb side, which is +y on the right hand, -y on the left.
  - {name: r_wrist_a,   link: R_ELBOW_Y_S,    offset_m: [0.0, 0.04, 0.02],      stiffness_N_per_m: 1000}  # radial (thumb) side
  - {name: r_wrist_b,   link: R_ELBOW_Y_S,    offset_m: [0.0, -0.04, 0.02],     stiffness_N_per_m: 1000}  # ulnar side
  - {name: l_wrist_a,   link: L_ELBOW_Y_S,    offset_m: [0.0, -0.04, 0.02],     stiffness_N_per_m: 1000}  # radial (thumb) side
  - {name: l_wrist_b,   link: L_ELBOW_Y_S,    offset_m: [0.0, 0.04, 0.02],      stiffness_N_per_m: 1000}  # ulnar side
  - {name: r_hand,      link: R_WRIST_Y_S,    offset_m: [0.02, -0.04, -0.06],   stiffness_N_per_m: 1000}  # back of the hand, index side (fingers at y -0.016)
  - {name: l_hand,      link: L_WRIST_Y_S,    offset_m: [0.02, 0.04, -0.06],    stiffness_N_per_m: 1000}
  # The human base-link markers (sec. 4.3) on the pelvis (PELVIS_S: hips at y +-0.096): they make
  # the base pose observable, which the torso markers alone leave redundant with the waist joints.
  - {name: pelvis_lf,   link: PELVIS_S,       offset_m: [0.10, 0.12, 0.05],     stiffness_N_per_m: 1000}  # left ASIS
  - {name: pelvis_rf,   link: PELVIS_S,       offset_m: [0.10, -0.12, 0.05],    stiffness_N_per_m: 1000}  # right ASIS
  - {name: pelvis_lb,   link: PELVIS_S,       offset_m: [-0.10, 0.05, 0.07],    stiffness_N_per_m: 1000}  # left PSIS
  - {name: pelvis_rb,   link: PELVIS_S,       offset_m: [-0.10, -0.05, 0.07],   stiffness_N_per_m: 1000}  # right PSIS

# The wrist sensors rhsensor/lhsensor are massless leaves fixed to R_WRIST_Y_S/L_WRIST_Y_S with an
# identity origin (Choreonoid convention: the sensor is in the joint R_WRIST_Y and measures that
# link and all beyond it). Mass/COG: R_WRIST_Y_S (0.5 kg) + 6 finger links (0.2 kg each), zero
# configuration, in the sensor frame, computed by
#   python3 tools/robot_gen/mass_beyond.py ../shared/data/robots/jvrc1.urdf rhsensor
hands:                            # frames J_h,k of sec. 5.2 and the wrist F/T sensors of sec. 5.1
  right:
    link: r_wrist                 # hand frame (URDF virtual wrist frame); the hand-spring hinge point
    wrist_marker: r_wrist_a       # marker whose distance measures contact (sec. 6.4)
    hand_markers: [r_wrist_a, r_wrist_b, r_hand]  # the set H of sec. 5.2 (springs the hand spring takes over)
    ft_sensor_link: rhsensor      # sensor frame; wrench measured there, in that frame
    mass_beyond_sensor_kg: 1.7    # static gravity compensation (sec. 5.1)
    cog_beyond_sensor_m: [0.0, 0.003176, -0.103412]   # in the sensor frame
  left:
    link: l_wrist                 # hand frame (URDF virtual wrist frame); the hand-spring hinge point
    wrist_marker: l_wrist_a       # marker whose distance measures contact (sec. 6.4)
    hand_markers: [l_wrist_a, l_wrist_b, l_hand]  # the set H of sec. 5.2 (springs the hand spring takes over)
    ft_sensor_link: lhsensor      # sensor frame; wrench measured there, in that frame
    mass_beyond_sensor_kg: 1.7    # static gravity compensation (sec. 5.1)
    cog_beyond_sensor_m: [0.0, -0.003176, -0.103412]  # in the sensor frame

# Home posture [rad] (unlisted joints 0): knees bent so the legs are not singular, elbows
# slightly bent, inside the joint-limit safety distance. Balancing starts here (sec. 3.2).
home_posture_rad: {R_HIP_P: -0.3, R_KNEE: 0.6, R_ANKLE_P: -0.3, L_HIP_P: -0.3, L_KNEE: 0.6, L_ANKLE_P: -0.3, R_ELBOW_P: -0.3, L_ELBOW_P: -0.3}

joint_limit_safety_distance_rad: 0.1   # delta of the repellent torque tau_l (sec. 3.1)

simulated_inertia:                # diagonal constant M of eq. 2 (sec. 6.1)
  bandwidth_rad_s: 100.0          # M_ii = max over postures of K_ii / 100^2: no coordinate is faster than 100 rad/s (0.2 rad per 2 ms tick); the slowest coupled modes (arm twist) ~7 rad/s
  joint_kg_m2: 0.002              # lower bound of every joint's inertia (the value itself without a bandwidth)
  base_linear_kg: 1.0             # lower bound, base translation (xi_v)
  base_angular_kg_m2: 0.1         # lower bound, base rotation (xi_omega)
