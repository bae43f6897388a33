# The smoothness knob ladder under a real camera (scenarios/realistic/smoothness,
# tools/make_realistic.py: shading,
# a plainer suit, optical and motion blur, noise, JPEG 75, arms moving, a hand fit 3 deg / 2 cm
# off, refined, brightness compensated), over five draws of the hand-fit error and of the noise.
# Analysis: real_camera/README.md. Reproduce:
#   ./build/skiskill sweep results/sensitivity/real_camera_smoothness.yaml \
#       --out results/sensitivity/real_camera_smoothness
#   /usr/bin/python3 tools/real_camera_study.py results/sensitivity/real_camera_smoothness
name: real_camera_smoothness
ladder: ../../scenarios/realistic/smoothness/ladder.yaml
cells:
  - {init_error_seed: 11, degrade_seed: 7}
  - {init_error_seed: 211, degrade_seed: 207}
  - {init_error_seed: 311, degrade_seed: 307}
  - {init_error_seed: 411, degrade_seed: 407}
  - {init_error_seed: 511, degrade_seed: 507}
