# One-knob ladder 'stance', level stance0: the default smooth, symmetric skier with one knob turned.
name: stance0
duration_s: 3.0
fps: 30
seed: 500
stance: {extra_width_m: 0.03, variation_rms_m: 0.0}
