# The default skier of docs/contracts.md: 1.70 m tall, 9 parts, 22 motion parameters.
# Every part's frame is parallel to W at zero pose (x forward, y left, z up); a joint's rotation is
# Rz(rz)·Ry(ry)·Rx(rx) relative to its parent. Lengths in metres, limits in radians (translations in
# metres). Mesh paths are relative to this file.
name: default-skier
parts:
  - name: trunk            # with head; origin at the pelvis centre, between the hip joints
    parent: ~
    joint_in_parent: [0, 0, 0]
    dofs: [tx, ty, tz, rx, ry, rz]
    mesh: meshes/trunk.obj
  - name: r_upper_arm
    parent: trunk
    joint_in_parent: [0, -0.19, 0.50]   # right shoulder
    dofs: [rx, ry]
    mesh: meshes/upper_arm.obj
  - name: r_lower_arm
    parent: r_upper_arm
    joint_in_parent: [0, 0, -0.30]      # elbow
    dofs: [rx, ry]
    mesh: meshes/lower_arm.obj
  - name: l_upper_arm
    parent: trunk
    joint_in_parent: [0, 0.19, 0.50]
    dofs: [rx, ry]
    mesh: meshes/upper_arm.obj
  - name: l_lower_arm
    parent: l_upper_arm
    joint_in_parent: [0, 0, -0.30]
    dofs: [rx, ry]
    mesh: meshes/lower_arm.obj
  - name: r_upper_leg
    parent: trunk
    joint_in_parent: [0, -0.09, 0]      # right hip
    dofs: [rx, ry, rz]
    mesh: meshes/upper_leg.obj
  - name: r_lower_leg               # with foot
    parent: r_upper_leg
    joint_in_parent: [0, 0, -0.42]      # knee
    dofs: [ry]
    mesh: meshes/lower_leg.obj
  - name: l_upper_leg
    parent: trunk
    joint_in_parent: [0, 0.09, 0]
    dofs: [rx, ry, rz]
    mesh: meshes/upper_leg.obj
  - name: l_lower_leg
    parent: l_upper_leg
    joint_in_parent: [0, 0, -0.42]
    dofs: [ry]
    mesh: meshes/lower_leg.obj
# [lower, upper]. +rx swings a hanging limb toward the skier's left (+y): a right arm's abduction is
# negative, a left arm's positive. -ry swings it forward (hip flexion, arm raised forward); +ry on a
# lower leg bends the knee.
limits:
  trunk.tx: [-1000, 1000]
  trunk.ty: [-1000, 1000]
  trunk.tz: [-10, 10]
  trunk.rx: [-0.8, 0.8]
  trunk.ry: [-0.6, 1.3]
  trunk.rz: [-1.2, 1.2]
  r_upper_arm.rx: [-2.6, 0.3]
  r_upper_arm.ry: [-2.6, 1.0]
  r_lower_arm.rx: [-0.6, 0.6]
  r_lower_arm.ry: [-2.6, 0.05]
  l_upper_arm.rx: [-0.3, 2.6]
  l_upper_arm.ry: [-2.6, 1.0]
  l_lower_arm.rx: [-0.6, 0.6]
  l_lower_arm.ry: [-2.6, 0.05]
  r_upper_leg.rx: [-0.9, 0.9]
  r_upper_leg.ry: [-2.2, 0.6]
  r_upper_leg.rz: [-0.9, 0.9]
  r_lower_leg.ry: [0.0, 2.5]
  l_upper_leg.rx: [-0.9, 0.9]
  l_upper_leg.ry: [-2.2, 0.6]
  l_upper_leg.rz: [-0.9, 0.9]
  l_lower_leg.ry: [0.0, 2.5]
