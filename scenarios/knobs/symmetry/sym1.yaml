# One-knob ladder 'symmetry', level sym1: the default smooth, symmetric skier with one knob turned.
name: sym1
duration_s: 3.0
fps: 30
seed: 201
asymmetry: {phase_lag_rad: 0.3, amplitude_mismatch: 0.1}
