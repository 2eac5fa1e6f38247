# mimeticd configuration: `mimeticd --config /etc/mimetic/mimeticd.yaml` (mimeticd.service).
# Installed by the mimetic package as a dpkg conffile: your edits survive upgrades. Every path is
# absolute; the robot, CAN and marker files are the package's defaults, also conffiles.
robot: /etc/mimetic/robots/default.yaml            # robot model, schema mimetic-robot/1 (its URDF sits next to it)
can: /etc/mimetic/can/default.yaml                 # CAN buses and devices, schema mimetic-can/1
markers: /etc/mimetic/markers/upper_body_20.yaml   # the human marker set, schema mimetic-markers/1
state_dir: /var/lib/mimetic                        # trained models (models/) and recordings (recordings/); the unit's StateDirectory
shell_device: /dev/ttyS1                           # UART of the serial diagnostics shell (ttyS0 is the kernel console); "" opens a pty instead
