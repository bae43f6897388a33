# Kalman / RTS smoothing strength (process noise on rotations, rad/s^2/sqrt(Hz); default 3): does the
# smoother erase the jerk that tells skiers apart?
name: kalman
ladder: ../../scenarios/paper/ladder.yaml
grid:
  kalman_accel_sigma: [3, 1, 0.3, 10, 30]
