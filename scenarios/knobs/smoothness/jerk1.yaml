# One-knob ladder 'smoothness', level jerk1: the default smooth, symmetric skier with one knob turned.
name: jerk1
duration_s: 3.0
fps: 30
seed: 301
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.03, phase_rad: 0.3}]
  tremor: {rms_rad: 0.002, rms_m: 0.0, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.1, duration_s: 0.2}
