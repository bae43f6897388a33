# The smoothness knob ladder over 20 s (12.5 periods) at 20 fps, best first.
name: long-knob-smoothness-20s
expected_order: [jerk0, jerk1, jerk2, jerk3, jerk4]
check: [smoothness, combined]
skiers:
  - {name: jerk0, scenario: jerk0.yaml}
  - {name: jerk1, scenario: jerk1.yaml}
  - {name: jerk2, scenario: jerk2.yaml}
  - {name: jerk3, scenario: jerk3.yaml}
  - {name: jerk4, scenario: jerk4.yaml}
