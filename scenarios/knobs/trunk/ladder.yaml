# Graded upper-body instability (trunk rotation wobble), best first.
name: knob-trunk
expected_order: [wobble0, wobble1, wobble2, wobble3, wobble4]
check: [intermediate_observer]
skiers:
  - {name: wobble0, scenario: wobble0.yaml}
  - {name: wobble1, scenario: wobble1.yaml}
  - {name: wobble2, scenario: wobble2.yaml}
  - {name: wobble3, scenario: wobble3.yaml}
  - {name: wobble4, scenario: wobble4.yaml}
