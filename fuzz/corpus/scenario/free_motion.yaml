# The paper's free-motion test (Sec. V-B): open-loop minimum-jerk moves at up to 1 m/s and
# 3 m/s² with rotations up to 90°, the aluminium cylinder, no contact. Exact load parameters.
name: free_motion
description: open loop, MinimumJerkTrajectory::standard(), exact Φ, no contact
mode: open_loop
duration: 100                # s, capped by the trajectory's length
seed: 7
script_delay: 1.0          # s at rest at the start (offset estimation) before the script
parameter_error: 0
trajectory: {type: standard_minimum_jerk}   # standard_minimum_jerk | standard_sinusoid | minimum_jerk
sensor: {offset: [1.5, -2.0, 3.0, 0.05, -0.03, 0.02]}
