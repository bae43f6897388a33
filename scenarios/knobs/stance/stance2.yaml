# One-knob ladder 'stance', level stance2: the default smooth, symmetric skier with one knob turned.
name: stance2
duration_s: 3.0
fps: 30
seed: 502
stance: {extra_width_m: 0.03, variation_rms_m: 0.02}
