# The paper ladder over 8 s (about 5 periods) at 30 fps, best first.
name: long-paper-8s
expected_order: [expert_a, expert_b, intermediate, beginner]
skiers:
  - {name: expert_a, scenario: expert_a.yaml}
  - {name: expert_b, scenario: expert_b.yaml}
  - {name: intermediate, scenario: intermediate.yaml}
  - {name: beginner, scenario: beginner.yaml}
