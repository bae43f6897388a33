# Graded left/right asymmetry (lag and amplitude mismatch of the left leg), best first.
name: knob-symmetry
expected_order: [sym0, sym1, sym2, sym3, sym4]
check: [similarity, beginner_observer]
skiers:
  - {name: sym0, scenario: sym0.yaml}
  - {name: sym1, scenario: sym1.yaml}
  - {name: sym2, scenario: sym2.yaml}
  - {name: sym3, scenario: sym3.yaml}
  - {name: sym4, scenario: sym4.yaml}
