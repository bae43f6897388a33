# One-knob ladder 'trunk', level wobble2: the default smooth, symmetric skier with one knob turned.
name: wobble2
duration_s: 3.0
fps: 30
seed: 402
trunk: {wobble_rms_rad: 0.02, sway_rms_m: 0.0}
