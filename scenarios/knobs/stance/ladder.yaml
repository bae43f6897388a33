# Graded stance variation (distance between the feet), best first.
name: knob-stance
expected_order: [stance0, stance1, stance2, stance3, stance4]
check: [similarity, expert_observer]
skiers:
  - {name: stance0, scenario: stance0.yaml}
  - {name: stance1, scenario: stance1.yaml}
  - {name: stance2, scenario: stance2.yaml}
  - {name: stance3, scenario: stance3.yaml}
  - {name: stance4, scenario: stance4.yaml}
