# Pose differentiation (Sec. V-A, Fig. 4-5): sums of sinusoids on all six coordinates with
# robot pose noise; the log's truth vs estimate columns compare the pipeline's differentiator (the
# demo runs the paper's KF/EKF) and, offline, KDL.
name: estimator_comparison
description: open loop, SinusoidTrajectory::standard(20 s), pose noise 10 µm / 1e-5 rad
mode: open_loop
duration: 20
seed: 7
script_delay: 1.0          # s at rest at the start (offset estimation) before the script
parameter_error: 0
robot: {position_noise: 1.0e-5, rotation_noise: 1.0e-5, quaternion_sign: alternating}
trajectory: {type: standard_sinusoid, duration: 20}
