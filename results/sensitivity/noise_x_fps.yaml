# Sensor noise x frame rate on the paper ladder (results/sensitivity/noise_x_fps/). Each factor runs
# from its least degraded level: the first level is the baseline the summary scans from.
name: noise-x-fps
ladder: ../../scenarios/paper/ladder.yaml
grid:
  noise_sigma_grey: [0, 2, 4, 8, 12, 16]
  fps: [60, 30, 20, 15, 10]
