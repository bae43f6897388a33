# One-knob ladder 'smoothness', level jerk4: the default smooth, symmetric skier with one knob turned.
# Long variant: 8 s at 30 fps, the same motion slower down the slope
# (about 10 m from start_x_m -5) so that the skier stays in view.
name: jerk4
duration_s: 8
fps: 30
seed: 304
slalom: {speed_mps: 1.25, start_x_m: -5.0}
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.15, phase_rad: 0.3}]
  tremor: {rms_rad: 0.01, rms_m: 0.0, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.5, duration_s: 0.2}
