# CRS robot arm of the ME446-style inverse-dynamics lab (seed 003), heavier end-effector: the lab's
# disk weight (1.54 kg at 0.32 m from the elbow axis, MATLAB script) lumped into link 3. Everything
# but link 3's mass and the p vector is as in crs_arm.yaml.
#
# Kinematics: the lab's forward kinematics (254 mm column, two 254 mm links),
#   x = 254 (cos t2 + cos(t2+t3)) cos t1,  z = 254 - 254 sin t2 - 254 sin(t2+t3)   [mm, DH angles]
# with the lab's motor angles  t1 = th1m,  t2 = th2m - pi/2,  t3 = th3m - th2m + pi/2.
# The DH offsets below absorb the constants, so the model's joint variables are
#   q1 = th1m,  q2 = th2m,  q3 = th3m - th2m        (q = S thm,  S = [1 0 0; 0 1 0; 0 -1 1]).
# q = 0 is the lab's motor zero: link 2 vertical (up), link 3 horizontal (forward).
#
# Dynamics of joints 2 and 3 in motor angles, as the lab writes them (p1..p5 below):
#   D = [p1, -p3 sin(th3m-th2m); -p3 sin(th3m-th2m), p2]
#   C thm' = [-p3 cos(th3m-th2m) th3m'^2;  p3 cos(th3m-th2m) th2m'^2]
#   G = [-p4 g sin th2m; -p5 g cos th3m]
# The model realises them as  M_m = S^T M S,  V_m = S^T V,  G_m = S^T G.
#
# Units: as in the lab code, torques are in the lab's command units (the controller output, limited
# to +-5) and p1..p5 are the lab's values, which its MATLAB script computes in SI and divides by
# TorqueConst = 6 N m per unit. Masses and inertias here are therefore "SI / torque_unit"; lengths
# are metres and gravity is the lab's g = 9.8 m/s^2. Friction parameters are the lab's tuned values
# (code, not the commented-out "provided" ones), also in command units.
name: crs_arm_heavy
convention: dh
gravity: [0, 0, -9.8]
parameters:
  torque_unit: 6          # N m per lab command unit (MATLAB script's TorqueConst)
  l1: 254mm               # column height (base to shoulder axis)
  l2: 254mm               # shoulder axis to elbow axis
  l3: 254mm               # elbow axis to end-effector point
  # The lab's dynamic parameters with the weight (code: p_2[5] = {0.0466, 0.0388, 0.0284, 0.01405,
  # 0.1298}).
  p1: 0.0466              # m2 lc2^2 + m3 l2^2 + I2zz (incl. motor 2 rotor)
  p2: 0.0388              # m3 lc3^2 + I3zz (incl. motor 3 rotor and the weight)
  p3: 0.0284              # m3 l2 lc3
  # The code prints 0.01405: a stray 0. The MATLAB script gives
  # (ml2*lc2 + (ml3+Mw)*L2)/6 = 0.14054, and adding weight at the tip cannot lower the shoulder's
  # gravity load below the normal 0.0753.
  p4: 0.1405              # m2 lc2 + m3 l2
  # p5 = m3 lc3 = p3 / l2 for any rigid link 3. The code's 0.1298 comes from the script's
  # ml3*lc3T + Mw*Lw (lc3T where lc3 belongs); the physically consistent value is
  # ml3*lc3 + Mw*Lw = 0.67178/6 = 0.11196, which p3/l2 = 0.11181 matches to rounding.
  p5: p3 / l2
  # Free choices: the MATLAB script's link masses, scaled to command units. With them the derived
  # COM distances and inertias below come out at the script's values (lc2 ~ 0.125,
  # lc3 ~ lc3T = 0.251).
  m1: 2 / torque_unit     # column + shoulder housing (no effect on the dynamics: COM on axis 1)
  m2: 1.3 / torque_unit
  m3: (1.14 + 1.54) / torque_unit   # forearm + weight (ml3 + Mw)
  J1: 0.1 / torque_unit   # the lab's joint-1 feed-forward inertia (J1 = 0.0167), here link 1's
                          # own inertia about axis 1; links 2 and 3 add their pose-dependent part
  lc2: (p4 - m3*l2) / m2  # shoulder axis to link-2 COM, along link 2
  lc3: p5 / m3            # elbow axis to link-3 COM, along link 3
  I2zz: p1 - m2*lc2*lc2 - m3*l2*l2   # link 2 about its COM, about the joint axis
  I3zz: p2 - m3*lc3*lc3              # link 3 about its COM, about the joint axis
joints:
  - name: q1
    type: revolute
    dh: {a: 0, alpha: -90deg, d: l1, offset: 0}
    limits: {effort: 5}
    friction: {viscous: [0.26, 0.25], coulomb: [0.4, -0.38], band: {velocity: 0.09, slope: 3.6}}
  - name: q2
    type: revolute
    dh: {a: l2, alpha: 0, d: 0, offset: -90deg}
    limits: {effort: 5}
    friction: {viscous: [0.22, 0.275], coulomb: [0.43, -0.43], band: {velocity: 0.049, slope: 3.6}}
  - name: q3
    type: revolute
    dh: {a: l3, alpha: 0, d: 0, offset: 90deg}
    limits: {effort: 5}
    friction: {viscous: [0.29, 0.29], coulomb: [0.4, -0.4], band: {velocity: 0.049, slope: 3.6}}
links:
  # Frame 1: on the shoulder axis at height l1, y1 pointing down along axis 1, z1 = shoulder axis.
  - name: column
    mass: m1
    com: [0, l1/2, 0]
    inertia: {xx: 0.7*J1, yy: J1, zz: 0.7*J1, xy: 0, xz: 0.05*J1, yz: 0, about: com}
  # Frame 2: on the elbow axis, x2 along link 2 (towards the elbow), z2 parallel to axis 2.
  # Only zz enters the joint-2/3 dynamics; the other entries couple to joint 1.
  - name: upper_arm
    mass: m2
    com: [lc2 - l2, 0, 0]
    inertia: {xx: 0.3*I2zz, yy: 0.8*I2zz, zz: I2zz, xy: 0.02*I2zz, xz: -0.03*I2zz, yz: 0.01*I2zz}
  # Frame 3: at the end-effector point, x3 along link 3.
  - name: forearm
    mass: m3
    com: [lc3 - l3, 0, 0]
    inertia: {xx: 0.3*I3zz, yy: 0.8*I3zz, zz: I3zz, xy: -0.02*I3zz, xz: 0.03*I3zz, yz: 0.01*I3zz}
tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
