name: imu_faults
mode: closed_loop
duration: 4.0
imu: {enabled: true, fuse: true, rate: 800, translation: [0.0, 0.04, 0.02], rotation: [0.7071, 0, 0, 0.7071], gyro_bias_walk: 1.0e-5}
human:
  pushes:
    - {start: 1.0, duration: 2.0, ramp: 0.3, force: [8, 0, 0], point: [0, 0, 0.038]}
faults:
  - {kind: imu_missing, start: 1.5, end: 1.7}
  - {kind: imu_stale, start: 2.0, end: 2.2}
  - {kind: imu_nan, start: 2.5, end: 2.7}
  - {kind: robot_held, start: 3.0, end: 3.2}
  - {kind: clock_stuck, start: 3.5, end: 3.6}
