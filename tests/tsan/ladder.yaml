# ThreadSanitizer's ladder (.ci/sanitize.sh tsan): three skiers for two workers, so that one
# worker takes a second skier while the other still runs. Short clips: the job checks threads.
name: tsan
skiers:
  - {name: smooth, scenario: smooth.yaml}
  - {name: jerky, scenario: jerky.yaml}
  - {name: lopsided, scenario: lopsided.yaml}
