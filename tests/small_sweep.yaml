# A small sweep for CI: a noise-free and a noisy cell on the smooth-vs-jerky pair.
name: ci-small
ladder: ../scenarios/knobs/pairs/smoothness.yaml
grid:
  noise_sigma_grey: [0, 6]
