# Error of the hand-fitted first pose (Gaussian, every joint and trunk rotation) on the paper ladder.
name: init-error
ladder: ../../scenarios/paper/ladder.yaml
grid:
  init_error_rad: [0, 0.026, 0.052, 0.087, 0.131, 0.175]
