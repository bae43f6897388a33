# Intermediate: the legs drift apart (a lag, unequal amplitudes, a component in the right leg
# only), the motion hesitates at the turn changes.
# Long variant: 20 s at 20 fps, the same motion slower down the slope
# (about 10 m from start_x_m -5) so that the skier stays in view.
name: intermediate
duration_s: 20
fps: 20
seed: 103
slalom: {period_s: 1.6, speed_mps: 0.5, amplitude_m: 0.44, start_x_m: -5.0}
asymmetry:
  phase_lag_rad: 0.6
  amplitude_mismatch: 0.3
  right_only: {order: 3, amplitude: 0.05, phase_rad: 0.5}
jerkiness:
  extra_harmonics: [{order: 4, amplitude: 0.06, phase_rad: 1.0}, {order: 6, amplitude: 0.04, phase_rad: 0.2}]
  tremor: {rms_rad: 0.006, rms_m: 0.002, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.35, duration_s: 0.2}
trunk: {wobble_rms_rad: 0.01, sway_rms_m: 0.005}
