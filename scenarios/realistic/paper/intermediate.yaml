# Written by tools/make_realistic.py from scenarios/paper/intermediate.yaml: edit that file, then rerun the script.
# Intermediate: the legs drift apart (a lag, unequal amplitudes, a component in the right leg
# only), the motion hesitates at the turn changes.
name: intermediate
duration_s: 3.1
fps: 30
seed: 103
slalom: {period_s: 1.6, speed_mps: 3.0, amplitude_m: 0.44, start_x_m: -5.0}
asymmetry:
  phase_lag_rad: 0.6
  amplitude_mismatch: 0.3
  right_only: {order: 3, amplitude: 0.05, phase_rad: 0.5}
jerkiness:
  extra_harmonics: [{order: 4, amplitude: 0.06, phase_rad: 1.0}, {order: 6, amplitude: 0.04, phase_rad: 0.2}]
  tremor: {rms_rad: 0.006, rms_m: 0.002, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.35, duration_s: 0.2}
trunk: {wobble_rms_rad: 0.01, sway_rms_m: 0.005}
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
