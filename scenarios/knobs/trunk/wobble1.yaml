# One-knob ladder 'trunk', level wobble1: the default smooth, symmetric skier with one knob turned.
name: wobble1
duration_s: 3.0
fps: 30
seed: 401
trunk: {wobble_rms_rad: 0.01, sway_rms_m: 0.0}
