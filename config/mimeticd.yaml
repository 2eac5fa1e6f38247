# mimeticd development configuration: `mimeticd --config config/mimeticd.yaml` from the repository
# (the robot's controller uses /etc/mimetic/mimeticd.yaml, firmware/packaging/mimeticd.yaml).
# `mimeticd --check-config` prints what was loaded. Schema mimetic-daemon/1, declared in
# firmware/src/daemon/daemon_config.cpp: this file lists every key with its default, unit and
# bounds. Every key except schema, robot, can, markers and state_dir is optional (the default
# shown here applies); unknown keys are errors. Relative paths are relative to this file's folder.
schema: mimetic-daemon/1                # required, exact string
robot: robots/default.yaml              # required: robot model, schema mimetic-robot/1 (must exist)
can: can/default.yaml                   # required: CAN buses and devices, schema mimetic-can/1 (must exist)
markers: markers/upper_body_20.yaml     # required: human marker set, schema mimetic-markers/1 (must exist)
state_dir: ../build/mimeticd-state      # required: trained models (models/), recordings; mimeticd creates it

shell:                                  # serial diagnostics shell
  device: ""                            # serial device such as /dev/ttyS1; "" opens a pty (development)
  symlink: ../build/mimeticd-shell      # pty only: symlink to the pty slave (picocom/socat connect here); "" none
  baud: 115200                          # bit/s, a standard rate: 9600 19200 38400 57600 115200 230400 460800
                                        #   500000 576000 921600 1000000 1152000 1500000 2000000 ... 4000000
  arm_seconds: 30                       # s, 1..600: how long `arm` allows robot-moving commands

mocap:                                  # the marker stream over UDP
  port: 7001                            # 1..65535
  bind: 0.0.0.0                         # IPv4 address to bind (dotted quad); 0.0.0.0 = all interfaces
  allowed_sources: []                   # IPv4 senders accepted, e.g. [192.168.10.5]; [] = any sender
  lab_to_robot:                         # mocap (lab) frame -> robot world frame: yaw about z, then translation
    translation: [0, 0, 0]              # m, each -100..100: lab origin in the robot frame [x, y, z]
    yaw_deg: 0                          # deg, -180..180

loop:                                   # the real-time loop and process setup (STYLE.md practice 5)
  period_ms: 2                          # ms, 0.5..10: control period
  phase_ms: 0.5                         # ms, 0..10 and < period_ms: wake-ups this far past multiples of the period, away from the kernel's tick
  rt_priority: 80                       # 0..99: SCHED_FIFO priority of the loop thread; 0 = no SCHED_FIFO
  rt_cpu: 1                             # -1..1023: CPU the loop thread is pinned to; -1 = not pinned
  reserve_rt_cpu: true                  # true|false: with rt_cpu >= 0, the daemon's other threads stay off that CPU
  keep_cpu_awake: true                  # true|false: with rt_cpu >= 0, a SCHED_IDLE spinner keeps that CPU from idling between ticks
  dodge_interference: true              # true|false: with keep_cpu_awake, the spinner moves the loop's phase away from interruptions it sees near the wake-up
  lock_memory: true                     # true|false: mlockall at start
  overrun_fault_after: 5                # cycles, 1..1000: consecutive overruns that are a fault
  setup_failure: warning                # fatal|warning: a failed setup step stops mimeticd or is reported

damping:                                # the damping design beside the loop
  period_ms: 50                         # ms, 10..500
  stale_ms: 150                         # ms, 20..5000 and > damping.period_ms: older designs are stale

monitors:                               # supervisor thresholds (supervisor::MonitorConfig)
  mocap_degraded_ms: 30                 # ms, 1..1000: no mocap frame for this long = degraded
  mocap_lost_ms: 200                    # ms, 1..10000 and >= mocap_degraded_ms: mocap lost
  stale_feedback_cycles: 3              # cycles, 1..1000 without fresh drive feedback
  joint_limit_margin_rad: 0.05          # rad, 0..0.5: distance to a URDF limit that counts as near
  velocity_limit_factor: 1.1            # 0.5..3: overspeed above this times the URDF velocity limit
  min_usable_markers: 10                # 0..64: fewer usable markers is an alarm

homing:
  speed_fraction: 0.25                  # (0, 1]: fraction of each joint's URDF velocity limit
  min_seconds: 1                        # s, 0..60: shortest homing motion

contact:                                # hand-to-marker distance d (paper sec. 6.4)
  force_limit_n: 50                     # N, 1..200: wrist force limit in contact
  d_min_m: 0.20                         # m, 0.01..2 and < d_free_m: full contact below
  d_free_m: 0.35                        # m, 0.01..2: free motion above

recorder:                               # black-box recorder (STYLE.md practice 7)
  seconds: 5                            # s, 1..60: ring length
  directory: ""                         # where dumps go; "" = <state_dir>/recordings
  demonstrations: ""                    # Teaching's demonstrations; "" = <state_dir>/demonstrations
  demonstration_seconds: 120            # s, 1..3600: longest demonstration (a longer one is cut)

# Gains the operator may set from the shell (`arm`, `gains set NAME VALUE`); the loop applies them
# at once. Names and units are the loop's: hand_spring_n_per_m (N/m, the hand spring of sec. 5.2),
# wrist_spring_n_per_m (N/m), force_limit_n (N, the contact force limit) and damping_ratio ("1",
# zeta of the 50 ms damping design); each at most once, with min <= default <= max. The loop starts
# at the defaults (force_limit_n's replaces contact.force_limit_n). Giving `gains:` replaces the
# whole list (a gain left out cannot be set); these are the defaults.
gains:
  - {name: hand_spring_n_per_m, unit: N/m, min: 1000, max: 60000, default: 48000}
  - {name: wrist_spring_n_per_m, unit: N/m, min: 0, max: 20000, default: 8000}
  - {name: force_limit_n, unit: N, min: 1, max: 200, default: 50}
  - {name: damping_ratio, unit: "1", min: 0.3, max: 1.5, default: 0.7}
