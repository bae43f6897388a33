# One cell, for the Slurm script test: the noise-free cell of the smooth-vs-jerky pair.
name: ci-tiny
ladder: ../scenarios/knobs/pairs/smoothness.yaml
grid:
  noise_sigma_grey: [0]
