# mimeticd configuration: `mimeticd --config /etc/mimetic/mimeticd.yaml` (mimeticd.service).
# Installed by the mimetic package as a dpkg conffile: your edits survive upgrades. Every path is
# absolute; the robot, CAN and marker files are the package's defaults, also conffiles.
# Schema mimetic-daemon/1: every key, default, unit and bound is listed in the development config
# (config/mimeticd.yaml in the sources); keys left out take their defaults. Check an edit with
# `mimeticd --config /etc/mimetic/mimeticd.yaml --check-config`.
schema: mimetic-daemon/1
robot: /etc/mimetic/robots/default.yaml            # robot model, schema mimetic-robot/1 (its URDF sits next to it)
can: /etc/mimetic/can/default.yaml                 # CAN buses and devices, schema mimetic-can/1
markers: /etc/mimetic/markers/upper_body_20.yaml   # the human marker set, schema mimetic-markers/1
state_dir: /var/lib/mimetic                        # trained models (models/), black-box dumps (recordings/), demonstrations (demonstrations/); the unit's StateDirectory

shell:
  device: /dev/ttyS1                               # UART of the serial diagnostics shell (ttyS0 is the kernel console); "" opens a pty instead
  symlink: ""                                      # pty only: symlink to the pty slave
  baud: 115200                                     # bit/s
  arm_seconds: 30                                  # s: how long `arm` allows robot-moving commands

mocap:
  port: 7001                                       # UDP port of the marker stream
  bind: 0.0.0.0                                    # IPv4 address to bind
  allowed_sources: []                              # IPv4 senders accepted, e.g. [192.168.10.5]; [] = any
  lab_to_robot: {translation: [0, 0, 0], yaw_deg: 0}   # m, deg: mocap frame -> robot frame

loop:
  period_ms: 2                                     # ms
  phase_ms: 0.5                                    # ms past multiples of the period: half a millisecond from the kernel's tick
  rt_priority: 80                                  # SCHED_FIFO; at most 90 (LimitRTPRIO in mimeticd.service)
  rt_cpu: 1                                        # the RT core (CPUAffinity=0 1 in mimeticd.service)
  reserve_rt_cpu: true                             # the daemon's other threads run on CPU 0
  keep_cpu_awake: true                             # CPU 1 never idles: the loop wakes on warm caches
  dodge_interference: true                         # the loop's phase moves away from periodic interruptions
  lock_memory: true
  overrun_fault_after: 5                           # consecutive overruns that are a fault
  setup_failure: fatal                             # on the robot a loop without real-time guarantees must not drive motors
