# One-knob ladder 'trunk', level wobble4: the default smooth, symmetric skier with one knob turned.
name: wobble4
duration_s: 3.0
fps: 30
seed: 404
trunk: {wobble_rms_rad: 0.05, sway_rms_m: 0.0}
