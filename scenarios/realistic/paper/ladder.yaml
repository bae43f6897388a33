# Written by tools/make_realistic.py from scenarios/paper/ladder.yaml: edit that file, then rerun the script.
# The paper's four skaters (section 6), best first. The built-in default ladder of `skiskill run`.
name: paper-ladder-realistic
expected_order: [expert_a, expert_b, intermediate, beginner]
skiers:
  - {name: expert_a, scenario: expert_a.yaml}
  - {name: expert_b, scenario: expert_b.yaml}
  - {name: intermediate, scenario: intermediate.yaml}
  - {name: beginner, scenario: beginner.yaml}
# Tracked as a real clip would be (tools/make_realistic.py):
tracker: {refine_hand_fit: true, brightness: true}
