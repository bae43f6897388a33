# Expert B: legs even more alike than expert A's, but the motion a little less smooth: a faint
# 5th harmonic and a slight hesitation at the turn changes, both in step in the two legs.
# Long variant: 20 s at 20 fps, the same motion slower down the slope
# (about 10 m from start_x_m -5) so that the skier stays in view.
name: expert_b
duration_s: 20
fps: 20
seed: 102
slalom: {period_s: 1.6, speed_mps: 0.5, amplitude_m: 0.46, start_x_m: -5.0}
asymmetry: {phase_lag_rad: 0.02}
jerkiness:
  extra_harmonics: [{order: 5, amplitude: 0.05, phase_rad: 0.3}]
  tremor: {rms_rad: 0.0015, rms_m: 0.0006, low_hz: 3, high_hz: 8}
  hesitation: {depth: 0.15, duration_s: 0.2}
