# Written by tools/make_realistic.py from scenarios/paper/expert_a.yaml: edit that file, then rerun the script.
# Expert A: the best of the paper's four. Parallel legs, continuous and very smooth motion. Only
# slightly better than expert B: smoother, though the left leg trails the right a little more.
name: expert_a
duration_s: 2.9
fps: 30
seed: 101
slalom: {period_s: 1.55, speed_mps: 3.4, amplitude_m: 0.48, start_x_m: -5.0}
asymmetry: {phase_lag_rad: 0.2}
jerkiness:
  tremor: {rms_rad: 0.001, rms_m: 0.0004, low_hz: 3, high_hz: 8}
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
