# One-knob ladder 'symmetry', level sym0: the default smooth, symmetric skier with one knob turned.
name: sym0
duration_s: 3.0
fps: 30
seed: 200
asymmetry: {phase_lag_rad: 0.0, amplitude_mismatch: 0.0}
