# One-knob ladder 'smoothness', level jerk1: the default smooth, symmetric skier with one knob turned.
# Long variant: 20 s at 20 fps, the same motion slower down the slope
# (about 10 m from start_x_m -5) so that the skier stays in view.
name: jerk1
duration_s: 20
fps: 20
seed: 301
slalom: {speed_mps: 0.5, start_x_m: -5.0}
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.03, phase_rad: 0.3}]
  tremor: {rms_rad: 0.002, rms_m: 0.0, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.1, duration_s: 0.2}
