# One-knob ladder 'stance', level stance1: the default smooth, symmetric skier with one knob turned.
name: stance1
duration_s: 3.0
fps: 30
seed: 501
stance: {extra_width_m: 0.03, variation_rms_m: 0.01}
