# ThreadSanitizer's skiers (.ci/sanitize.sh tsan): short clips.
name: lopsided
duration_s: 2.0
fps: 15
asymmetry: {phase_lag_rad: 0.6, amplitude_mismatch: 0.2}
