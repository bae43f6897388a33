# Seed: the keys the scenarios/ files rarely set.
name: "null"
duration_s: 0.5
fps: 24
render:
  width: 64
  height: 48
  texture: {image: tex/grain.png, seed: 3}
  background: uniform
degrade: {jpeg_quality: 50, frame_step: 2, motion_blur_samples: 3}
init_error:
  sigma_rad: 0.01
  offsets: {trunk.rx: 0.1, l_lower_leg.ry: -0.2}
jerkiness:
  extra_harmonics: [{order: 3, amplitude: 0.1, phase_rad: 1.0}]
