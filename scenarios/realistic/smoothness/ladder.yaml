# Written by tools/make_realistic.py from scenarios/knobs/smoothness/ladder.yaml: edit that file, then rerun the script.
# Graded jerkiness (5th harmonic, tremor, hesitations), best first.
name: knob-smoothness-realistic
expected_order: [jerk0, jerk1, jerk2, jerk3, jerk4]
check: [smoothness, combined]
skiers:
  - {name: jerk0, scenario: jerk0.yaml}
  - {name: jerk1, scenario: jerk1.yaml}
  - {name: jerk2, scenario: jerk2.yaml}
  - {name: jerk3, scenario: jerk3.yaml}
  - {name: jerk4, scenario: jerk4.yaml}
# Tracked as a real clip would be (tools/make_realistic.py):
tracker: {refine_hand_fit: true, brightness: true}
