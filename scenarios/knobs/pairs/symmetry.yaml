# Pair: symmetric against asymmetric legs
name: pair-symmetry
expected_order: [symmetric, asymmetric]
check: [similarity]
skiers:
  - {name: symmetric, scenario: ../symmetry/sym0.yaml}
  - {name: asymmetric, scenario: ../symmetry/sym4.yaml}
