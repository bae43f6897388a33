# Written by tools/make_realistic.py from scenarios/paper/beginner.yaml: edit that file, then rerun the script.
# Beginner: the motion is broken — deep hesitations at every turn change, jerky high harmonics,
# tremor — the trunk wobbles and the stance wanders. The legs are less alike than an expert's but,
# as in the paper, not the least alike of the four: most of the jerk is in both legs at once.
name: beginner
duration_s: 3.2
fps: 30
seed: 104
slalom: {period_s: 1.6, speed_mps: 2.6, amplitude_m: 0.40, start_x_m: -5.0}
asymmetry:
  phase_lag_rad: 0.3
  amplitude_mismatch: 0.15
jerkiness:
  extra_harmonics: [{order: 4, amplitude: 0.12, phase_rad: 0.4}, {order: 5, amplitude: 0.10, phase_rad: 2.0},
                    {order: 7, amplitude: 0.06, phase_rad: 1.1}]
  tremor: {rms_rad: 0.005, rms_m: 0.002, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.7, duration_s: 0.2}
  jitter: {rms_rad: 0.001, rms_m: 0.0005}
trunk: {wobble_rms_rad: 0.03, sway_rms_m: 0.015}
stance: {extra_width_m: 0.05, variation_rms_m: 0.03}
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
