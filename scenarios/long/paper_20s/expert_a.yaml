# Expert A: the best of the paper's four. Parallel legs, continuous and very smooth motion. Only
# slightly better than expert B: smoother, though the left leg trails the right a little more.
# Long variant: 20 s at 20 fps, the same motion slower down the slope
# (about 10 m from start_x_m -5) so that the skier stays in view.
name: expert_a
duration_s: 20
fps: 20
seed: 101
slalom: {period_s: 1.55, speed_mps: 0.5, amplitude_m: 0.48, start_x_m: -5.0}
asymmetry: {phase_lag_rad: 0.2}
jerkiness:
  tremor: {rms_rad: 0.001, rms_m: 0.0004, low_hz: 3, high_hz: 8}
