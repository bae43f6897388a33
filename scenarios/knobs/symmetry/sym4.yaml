# One-knob ladder 'symmetry', level sym4: the default smooth, symmetric skier with one knob turned.
name: sym4
duration_s: 3.0
fps: 30
seed: 204
asymmetry: {phase_lag_rad: 1.2, amplitude_mismatch: 0.4}
