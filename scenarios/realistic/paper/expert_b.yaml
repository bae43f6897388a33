# Written by tools/make_realistic.py from scenarios/paper/expert_b.yaml: edit that file, then rerun the script.
# Expert B: legs even more alike than expert A's, but the motion a little less smooth: a faint
# 5th harmonic and a slight hesitation at the turn changes, both in step in the two legs.
name: expert_b
duration_s: 3.0
fps: 30
seed: 102
slalom: {period_s: 1.6, speed_mps: 3.2, amplitude_m: 0.46, start_x_m: -5.0}
asymmetry: {phase_lag_rad: 0.02}
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.05, phase_rad: 0.3}]
  tremor: {rms_rad: 0.0015, rms_m: 0.0006, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.15, duration_s: 0.2}
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
