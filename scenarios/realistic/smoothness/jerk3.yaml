# Written by tools/make_realistic.py from scenarios/knobs/smoothness/jerk3.yaml: edit that file, then rerun the script.
# One-knob ladder 'smoothness', level jerk3: the default smooth, symmetric skier with one knob turned.
name: jerk3
duration_s: 3.0
fps: 30
seed: 303
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.1, phase_rad: 0.3}]
  tremor: {rms_rad: 0.007, rms_m: 0.0, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.35, duration_s: 0.2}
# The real camera (tools/make_realistic.py):
arms: moving
render:
  lighting: true
  texture: {contrast_grey: 20, feature_size_m: 0.06}
degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, noise_sigma_grey: 3,
          poisson_gain: 20, jpeg_quality: 75}
init_error: {sigma_rad: 0.0524, sigma_m: 0.02}
