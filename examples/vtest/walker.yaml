# The vtest walker (examples/vtest/README.md): the default body (body/model/skier.yaml) with a
# coat to mid-thigh as its trunk (meshes/coat_trunk.obj, make_coat_mesh.py) and a walker's joint
# ranges in place of a skier's. The ranges are a prior on walking, stated here, not fitted:
# the pelvis stays 0.80-0.95 m above the ground (a 1.70 m walker's hip height, +-7 cm for the
# bob of the gait and the fit), so that it cannot slide along the line of sight (earlier tries
# drifted to 0.21 m and 1.52 m); the trunk leans at most 0.15 rad sideways and -0.15..0.3 rad
# forward; the heading is free (+-3.2 rad); hips flex -0.6..0.4 rad (ry), abduct +-0.2, twist
# +-0.3; knees bend 0..1.1 rad (63 deg, about a walking swing's peak); arms swing +-1 rad.
name: vtest-walker-in-a-coat
parts:
  - name: trunk            # with head; origin at the pelvis centre, between the hip joints
    parent: ~
    joint_in_parent: [0, 0, 0]
    dofs: [tx, ty, tz, rx, ry, rz]
    mesh: meshes/coat_trunk.obj
  - name: r_upper_arm
    parent: trunk
    joint_in_parent: [0, -0.19, 0.50]   # right shoulder
    dofs: [rx, ry]
    mesh: ../../body/model/meshes/upper_arm.obj
  - name: r_lower_arm
    parent: r_upper_arm
    joint_in_parent: [0, 0, -0.30]      # elbow
    dofs: [rx, ry]
    mesh: ../../body/model/meshes/lower_arm.obj
  - name: l_upper_arm
    parent: trunk
    joint_in_parent: [0, 0.19, 0.50]
    dofs: [rx, ry]
    mesh: ../../body/model/meshes/upper_arm.obj
  - name: l_lower_arm
    parent: l_upper_arm
    joint_in_parent: [0, 0, -0.30]
    dofs: [rx, ry]
    mesh: ../../body/model/meshes/lower_arm.obj
  - name: r_upper_leg
    parent: trunk
    joint_in_parent: [0, -0.09, 0]      # right hip
    dofs: [rx, ry, rz]
    mesh: ../../body/model/meshes/upper_leg.obj
  - name: r_lower_leg               # with foot
    parent: r_upper_leg
    joint_in_parent: [0, 0, -0.42]      # knee
    dofs: [ry]
    mesh: ../../body/model/meshes/lower_leg.obj
  - name: l_upper_leg
    parent: trunk
    joint_in_parent: [0, 0.09, 0]
    dofs: [rx, ry, rz]
    mesh: ../../body/model/meshes/upper_leg.obj
  - name: l_lower_leg
    parent: l_upper_leg
    joint_in_parent: [0, 0, -0.42]
    dofs: [ry]
    mesh: ../../body/model/meshes/lower_leg.obj
# [lower, upper]. +rx swings a hanging limb toward the skier's left (+y): a right arm's abduction is
# negative, a left arm's positive. -ry swings it forward (hip flexion, arm raised forward); +ry on a
# lower leg bends the knee.
limits:
  trunk.tx: [-1000.0, 1000.0]
  trunk.ty: [-1000.0, 1000.0]
  trunk.tz: [0.8, 0.95]
  trunk.rx: [-0.15, 0.15]
  trunk.ry: [-0.15, 0.3]
  trunk.rz: [-3.2, 3.2]
  r_upper_arm.rx: [-0.6, 0.3]
  r_upper_arm.ry: [-1.0, 1.0]
  r_lower_arm.rx: [-0.6, 0.6]
  r_lower_arm.ry: [-1.5, 0.05]
  l_upper_arm.rx: [-0.3, 0.6]
  l_upper_arm.ry: [-1.0, 1.0]
  l_lower_arm.rx: [-0.6, 0.6]
  l_lower_arm.ry: [-1.5, 0.05]
  r_upper_leg.rx: [-0.2, 0.2]
  r_upper_leg.ry: [-0.6, 0.4]
  r_upper_leg.rz: [-0.3, 0.3]
  r_lower_leg.ry: [0.0, 1.1]
  l_upper_leg.rx: [-0.2, 0.2]
  l_upper_leg.ry: [-0.6, 0.4]
  l_upper_leg.rz: [-0.3, 0.3]
  l_lower_leg.ry: [0.0, 1.1]
