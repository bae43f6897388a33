# One-knob ladder 'symmetry', level sym3: the default smooth, symmetric skier with one knob turned.
name: sym3
duration_s: 3.0
fps: 30
seed: 203
asymmetry: {phase_lag_rad: 0.9, amplitude_mismatch: 0.3}
