# One-knob ladder 'symmetry', level sym2: the default smooth, symmetric skier with one knob turned.
name: sym2
duration_s: 3.0
fps: 30
seed: 202
asymmetry: {phase_lag_rad: 0.6, amplitude_mismatch: 0.2}
