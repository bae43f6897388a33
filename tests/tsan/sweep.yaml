# ThreadSanitizer's sweep (.ci/sanitize.sh tsan): two cells over the three-skier ladder.
name: tsan
ladder: ladder.yaml
grid:
  noise_sigma_grey: [0, 6]
