# Sensor noise x frame rate on the paper ladder (results/sensitivity/noise_x_fps/).
name: noise-x-fps
ladder: ../../scenarios/paper/ladder.yaml
grid:
  noise_sigma_grey: [0, 2, 4, 8, 12, 16]
  fps: [10, 15, 20, 30, 60]
