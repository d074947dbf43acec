# A hand-guiding cell: a KUKA robot with Ethernet RSI (KR C4, 4 ms IPO_FAST) and an ATI Net F/T
# on its flange. Every key not given here keeps config/default.yaml's value.
#
# As written, the addresses are those of the emulators on this computer:
#   loadcomp run --config config/cell_kuka_ati.yaml        # first: it listens for the robot
#   loadcomp emulate --config config/cell_kuka_ati.yaml    # then the emulated robot and sensor
# For the real cell, set drivers.robot.address to this PC's address on the RSI network (or
# leave 0.0.0.0), drivers.sensor.address to the Net F/T's, and the calibration's counts; set
# flange_to_sensor, load and the workspace for your cell. Commissioning: docs/kuka_rsi.md.

rate: 250   # Hz: the robot's cycle (IPO_FAST, 4 ms) paces the loop

# The sensor frame in the robot's TCP frame (the active $TOOL; with $TOOL = $NULLFRAME, the
# flange), from the mounting drawing: here 3 cm along the flange's z.
flange_to_sensor:
  translation: [0.0, 0.0, 0.03]
  rotation: [1.0, 0.0, 0.0, 0.0]

# The contact chain runs at the loop rate (the defaults: rate limit and a 15 Hz low-pass).
contact:
  offset:
    mode: estimate   # the offset is estimated at rest at start-up: do not touch the load then

admittance:
  # m, box in the base frame that the sensor origin never leaves: set it for the cell.
  workspace:
    min: [0.1, -0.5, 0.1]
    max: [0.9, 0.5, 0.8]

drivers:
  robot:
    type: kuka_rsi
    address: 0.0.0.0        # listen on every interface (the ETHERNET config's IP_NUMBER is this PC)
    port: 59152             # the ETHERNET config's PORT
    correction: absolute    # RSI_ON(#ABSOLUTE); the RECEIVE elements need HOLDON="1"
    cycle: ipo_fast         # 4 ms (ipo: 12 ms, then rate: 83.333…)
    sen_type: ImFree        # the ETHERNET config's SENTYPE
    correction_tag: RKorr   # RECEIVE tags RKorr.X … RKorr.C
    stop_tag: Stop          # RECEIVE tag wired to the STOP object: ends RSI_MOVECORR at shutdown
    precision: 4
    max_correction: [0.4, 0.5, 0.35, 0.8, 0.8, 0.8]   # m ×3, rad ×3, from the start pose
    timeout: 0.1            # s of silence that ends the run
    connect_timeout: 60     # s to wait for RSI_ON
  sensor:
    type: ati_netft
    address: 127.0.0.1      # the Net F/T (factory default 192.168.1.1)
    port: 49152
    counts_per_force: 1000000    # cfgcpf of netftapi2.xml (counts per N)
    counts_per_torque: 1000000   # cfgcpt (counts per N*m)
    streaming: realtime
    start_attempts: 10
    start_wait: 0.1
    bias_at_start: false
  max_tracking_error: 0.05  # m
  max_tracking_angle: 0.3   # rad
  stop_timeout: 3           # s
  priority: 80              # SCHED_FIFO, when permitted
