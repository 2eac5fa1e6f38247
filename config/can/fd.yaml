# The default robot's CAN devices on five CAN FD buses (1 Mbit/s arbitration, 5 Mbit/s data)
# instead of default.yaml's twelve classic ones: the same 30 CiA 402 drives and two ATI
# NETCANOEM wrist sensors. An FD frame of 6 data bytes at 5 Mbit/s takes about half a classic
# one, so a bus carries up to 7 drives at the 2 ms cycle (58 %); the sensors speak classic CAN
# (3 frames per read) and share the head's bus. Fewer buses mean fewer system calls per cycle:
# the hardware-in-loop session (tests/hil) runs mimeticd against mimetic-plant on this plan.
# The master heartbeat is 10 ms and the consumer time 1 s (default.yaml: 100 ms, 300 ms): the
# HIL session's virtual time runs slower than the plant's real time (a cycle takes milliseconds
# inside user-mode Linux), and the drives consume the master's heartbeat on real time.
# `mimetic model check config/robots/default.yaml --can config/can/fd.yaml` prints the loads.
schema: mimetic-can/1
cycle_period_s: 0.002
master: {node_id: 127, heartbeat_ms: 10}   # the firmware's own heartbeat, consumed by drives
timing:
  drive_heartbeat_ms: 100        # 0x1017 of every drive
  heartbeat_timeout_ms: 1000     # consumer time, both directions (0x1016 on the drives)
  sdo_timeout_ms: 100
  transition_timeout_ms: 500     # per CiA 402 state transition
buses:
  - {name: head, interface: canfd0, bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}
  - {name: right_arm, interface: canfd1, bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}
  - {name: left_arm, interface: canfd2, bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}
  - {name: right_leg, interface: canfd3, bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}
  - {name: left_leg, interface: canfd4, bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}
drives:
  - {joint: neck_y, bus: head, node_id: 1, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: neck_p, bus: head, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: neck_r, bus: head, node_id: 3, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_shoulder_p, bus: right_arm, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_shoulder_r, bus: right_arm, node_id: 2, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_shoulder_y, bus: right_arm, node_id: 3, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_elbow_p, bus: right_arm, node_id: 4, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_wrist_y, bus: right_arm, node_id: 5, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_wrist_r, bus: right_arm, node_id: 6, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_wrist_p, bus: right_arm, node_id: 7, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_shoulder_p, bus: left_arm, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_shoulder_r, bus: left_arm, node_id: 2, counts_per_rev: 131072, gear_ratio: 100, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_shoulder_y, bus: left_arm, node_id: 3, counts_per_rev: 131072, gear_ratio: 100, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_elbow_p, bus: left_arm, node_id: 4, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_wrist_y, bus: left_arm, node_id: 5, counts_per_rev: 131072, gear_ratio: 50, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_wrist_r, bus: left_arm, node_id: 6, counts_per_rev: 131072, gear_ratio: 50, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_wrist_p, bus: left_arm, node_id: 7, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: waist_y, bus: right_leg, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_hip_y, bus: right_leg, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_hip_r, bus: right_leg, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_hip_p, bus: right_leg, node_id: 4, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_knee_p, bus: right_leg, node_id: 5, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_ankle_p, bus: right_leg, node_id: 6, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_ankle_r, bus: right_leg, node_id: 7, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_y, bus: left_leg, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_r, bus: left_leg, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_p, bus: left_leg, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_knee_p, bus: left_leg, node_id: 4, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_ankle_p, bus: left_leg, node_id: 5, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_ankle_r, bus: left_leg, node_id: 6, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
ft_sensors:                      # identifiers base_id << 4 | opcode: 0x010..0x01F, 0x020..0x02F
  - {wrist: right, bus: head, base_id: 1}
  - {wrist: left, bus: head, base_id: 2}
