# The default robot's CAN buses (schema: config/can/README.md). 30 CiA 402 drives in cyclic
# synchronous position mode and the two ATI NETCANOEM wrist sensors on twelve 1 Mbit/s classic
# buses. A classic bus carries at most 3 drives at a 2 ms cycle (3 x (RPDO1 + TPDO1 + TPDO2) +
# SYNC = 55 % worst case; a 4th drive makes 72 % > 70 %), and a sensor's 3 frames per read fit
# beside 2 drives. `mimetic model check config/robots/default.yaml --can config/can/default.yaml`
# prints the loads.
schema: mimetic-can/1
cycle_period_s: 0.002
master: {node_id: 127, heartbeat_ms: 100}   # the firmware's own heartbeat, consumed by drives
timing:
  drive_heartbeat_ms: 100        # 0x1017 of every drive
  heartbeat_timeout_ms: 300      # consumer time, both directions (0x1016 on the drives)
  sdo_timeout_ms: 100
  transition_timeout_ms: 500     # per CiA 402 state transition
buses:
  - {name: head, interface: can0, bitrate_bps: 1000000, fd: false}
  - {name: torso, interface: can1, bitrate_bps: 1000000, fd: false}
  - {name: r_shoulder, interface: can2, bitrate_bps: 1000000, fd: false}
  - {name: r_elbow, interface: can3, bitrate_bps: 1000000, fd: false}
  - {name: r_wrist, interface: can4, bitrate_bps: 1000000, fd: false}
  - {name: l_shoulder, interface: can5, bitrate_bps: 1000000, fd: false}
  - {name: l_elbow, interface: can6, bitrate_bps: 1000000, fd: false}
  - {name: l_wrist, interface: can7, bitrate_bps: 1000000, fd: false}
  - {name: r_hip, interface: can8, bitrate_bps: 1000000, fd: false}
  - {name: r_shank, interface: can9, bitrate_bps: 1000000, fd: false}
  - {name: l_hip, interface: can10, bitrate_bps: 1000000, fd: false}
  - {name: l_shank, interface: can11, bitrate_bps: 1000000, fd: false}
drives:
  - {joint: neck_y, bus: head, node_id: 1, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: neck_p, bus: head, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: neck_r, bus: head, node_id: 3, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: waist_y, bus: torso, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_shoulder_p, bus: r_shoulder, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_shoulder_r, bus: r_shoulder, node_id: 2, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_shoulder_y, bus: r_shoulder, node_id: 3, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_elbow_p, bus: r_elbow, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: r_wrist_y, bus: r_elbow, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_wrist_r, bus: r_wrist, node_id: 1, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_wrist_p, bus: r_wrist, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_shoulder_p, bus: l_shoulder, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_shoulder_r, bus: l_shoulder, node_id: 2, counts_per_rev: 131072, gear_ratio: 100, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_shoulder_y, bus: l_shoulder, node_id: 3, counts_per_rev: 131072, gear_ratio: 100, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_elbow_p, bus: l_elbow, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.64}
  - {joint: l_wrist_y, bus: l_elbow, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_wrist_r, bus: l_wrist, node_id: 1, counts_per_rev: 131072, gear_ratio: 50, direction: -1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: l_wrist_p, bus: l_wrist, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: 1, offset_rad: 0.0, rated_torque_Nm: 0.32}
  - {joint: r_hip_y, bus: r_hip, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_hip_r, bus: r_hip, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_hip_p, bus: r_hip, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_knee_p, bus: r_shank, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_ankle_p, bus: r_shank, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: r_ankle_r, bus: r_shank, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_y, bus: l_hip, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_r, bus: l_hip, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_hip_p, bus: l_hip, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_knee_p, bus: l_shank, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_ankle_p, bus: l_shank, node_id: 2, counts_per_rev: 131072, gear_ratio: 160, direction: 1, offset_rad: 0.0, rated_torque_Nm: 1.27}
  - {joint: l_ankle_r, bus: l_shank, node_id: 3, counts_per_rev: 131072, gear_ratio: 160, direction: -1, offset_rad: 0.0, rated_torque_Nm: 1.27}
ft_sensors:                      # identifiers base_id << 4 | opcode: 0x010..0x01F, 0x020..0x02F
  - {wrist: right, bus: r_wrist, base_id: 1}
  - {wrist: left, bus: l_wrist, base_id: 2}
