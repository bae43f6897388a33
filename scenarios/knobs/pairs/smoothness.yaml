# Pair: smooth against jerky motion
name: pair-smoothness
expected_order: [smooth, jerky]
check: [smoothness, combined]
skiers:
  - {name: smooth, scenario: ../smoothness/jerk0.yaml}
  - {name: jerky, scenario: ../smoothness/jerk4.yaml}
