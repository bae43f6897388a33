# One-knob ladder 'trunk', level wobble0: the default smooth, symmetric skier with one knob turned.
name: wobble0
duration_s: 3.0
fps: 30
seed: 400
trunk: {wobble_rms_rad: 0.0, sway_rms_m: 0.0}
