# One-knob ladder 'trunk', level wobble3: the default smooth, symmetric skier with one knob turned.
name: wobble3
duration_s: 3.0
fps: 30
seed: 403
trunk: {wobble_rms_rad: 0.035, sway_rms_m: 0.0}
