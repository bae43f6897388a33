# Pair: stable against unstable upper body
name: pair-trunk
expected_order: [stable, unstable]
check: [intermediate_observer]
skiers:
  - {name: stable, scenario: ../trunk/wobble0.yaml}
  - {name: unstable, scenario: ../trunk/wobble4.yaml}
