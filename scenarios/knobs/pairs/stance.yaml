# Pair: constant against varying stance
name: pair-stance
expected_order: [constant, varying]
check: [similarity, expert_observer]
skiers:
  - {name: constant, scenario: ../stance/stance0.yaml}
  - {name: varying, scenario: ../stance/stance4.yaml}
