# ThreadSanitizer's skiers (.ci/sanitize.sh tsan): short clips, since what the job checks is the
# threads of `run --jobs 2` and `sweep --jobs 2`, not the tracking.
name: smooth
duration_s: 2.0
fps: 15
