# A hand-guiding cell: an ABB robot with Externally Guided Motion (EGM position guidance, 4 ms,
# RobotWare 6.07 or later, or RobotWare 7) and an ATI Net F/T on its flange. Every key not given
# here keeps config/default.yaml's value.
#
# As written, the addresses are those of the emulators on this computer:
#   loadcomp run --config config/cell_abb_ati.yaml        # first: it listens for the controller
#   loadcomp emulate --config config/cell_abb_ati.yaml    # then the emulated robot and sensor
# For the real cell, set drivers.robot.address to this PC's address on the controller's network
# (or leave 0.0.0.0) and the UdpUc device's Remote Address to it, drivers.sensor.address to the
# Net F/T's, and the calibration's counts; set flange_to_sensor, load and the workspace for your
# cell. Commissioning and the RAPID side: docs/abb_egm.md, drivers/abb/.

rate: 250   # Hz: EGM's \SampleRate of 4 ms paces the loop

# The F/T sensor frame in the TCP frame of EGMActPose's \Tool (tool0: the mounting flange), from
# the mounting drawing: here 3 cm along the flange's z.
flange_to_sensor:
  translation: [0.0, 0.0, 0.03]
  rotation: [1.0, 0.0, 0.0, 0.0]

contact:
  offset:
    mode: estimate   # the offset is estimated at rest at start-up: do not touch the load then

admittance:
  # m, box in the correction frame (EGM_FRAME_BASE: the robot's base) that the sensor origin
  # never leaves: set it for the cell.
  workspace:
    min: [0.1, -0.5, 0.1]
    max: [0.9, 0.5, 0.8]

drivers:
  robot:
    type: abb_egm
    address: 0.0.0.0          # listen on every interface (the UdpUc device's Remote Address is this PC)
    port: 6510                # the UdpUc device's Remote port number
    sample_rate: 4            # ms, EGMActPose \SampleRate (8 ms: rate 125)
    max_translation: [0.4, 0.5, 0.35]   # m per base axis from the pose where EGM started
    max_rotation: 0.8         # rad from the orientation where EGM started
    speed_reference: false    # true: also send EgmSensor.speedRef (EGM adds it, \PosCorrGain)
    timeout: 0.1              # s of silence that ends the run
    connect_timeout: 60       # s to wait for EGMRunPose (motors on, RAPID running, EGM running)
  sensor:
    type: ati_netft
    address: 127.0.0.1        # the Net F/T (factory default 192.168.1.1)
    port: 49152
    counts_per_force: 1000000    # cfgcpf of netftapi2.xml (counts per N)
    counts_per_torque: 1000000   # cfgcpt (counts per N*m)
    streaming: realtime
    start_attempts: 10
    start_wait: 0.1
    bias_at_start: false
  max_tracking_error: 0.08  # m: EGM lags its target by 40-80 ms (a few cm at full speed)
  max_tracking_angle: 0.3   # rad
  stop_timeout: 3           # s
  priority: 80              # SCHED_FIFO, when permitted
