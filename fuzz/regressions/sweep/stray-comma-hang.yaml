,# A small smesh for CI: a noise-freKKKKKKKKKKKKKKKKKKKKKKe and a noisy cell on the smooth-vs-jerky pair.
name: ci-small
ladder: ../scenarios/knobs/pairs/smoothness.yaml
grid:
  noise_sšššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššššigma_grey: [1, 6]
