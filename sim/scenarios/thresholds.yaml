# The paper's Fig. 7: free motion with 2 % errors on every load parameter; the raw contact
# estimate against the adaptive threshold (Eq. 31–32) and the fixed F_min alone.
name: thresholds
description: open loop as free_motion, 2 % parameter errors
mode: open_loop
duration: 100
seed: 7
script_delay: 1.0          # s at rest at the start (offset estimation) before the script
parameter_error: 0.02
trajectory: {type: standard_minimum_jerk}
sensor: {offset: [1.5, -2.0, 3.0, 0.05, -0.03, 0.02]}
