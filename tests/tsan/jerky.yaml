# ThreadSanitizer's skiers (.ci/sanitize.sh tsan): short clips.
name: jerky
duration_s: 2.0
fps: 15
jerkiness:
  hesitation: {depth: 0.8}
  extra_harmonics: [{order: 5, amplitude: 0.2}]
