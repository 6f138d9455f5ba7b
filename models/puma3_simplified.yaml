# Simplified PUMA (3-DOF articulated arm, R R R), after seed 002 (homework report, "Control in
# Robotics"): turntable (link 1), boom (link 2), arm (link 3); m1 = m2 = m3 = 1, l1 = l2 = l3 = 1,
# r_i = l_i / 2 (COM at mid-link), from the report's "Assumptions".
#
# Kinematics, standard (distal) DH, A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i):
#
#    i |  a  |  α   |  d  | θ_i
#    1 |  0  | 90°  | l1  | q1 + 90°
#    2 | l2  |  0   |  0  | q2
#    3 | l3  |  0   |  0  | q3
#
# The report's forward kinematics (its eqs. 1-3) is
#   Px = (l2 cos θ2 + l3 cos(θ2+θ3)) sin θ1,  Py = (...) cos θ1,  Pz = l2 sin θ2 + l3 sin(θ2+θ3) + l1,
# i.e. at θ1 = 0 the arm points along +y and θ1 turns it clockwise seen from above (about -z).
# A joint that turns about the base's +z cannot use that angle directly, so this model's joint 1
# has offset 90° (the zero pose is the report's: arm horizontal along +y) and q1 = -θ1, q2 = θ2,
# q3 = θ3. Frame 3 sits at the arm's tip, the report's point P, so the tool transform is identity.
#
# Dynamics. The report's mass matrix is that of point masses at the COMs (a1 = m2 r2² + m3 l2²,
# a2 = m3 r3², a3 = m3 r3 l2) plus constant inertias I1, I2, I3 that appear ONLY on the diagonal
# (m11 += I1, m22 += I2, m33 += I3; m23 = a2 + a3 cos q3 has no I3). A rigid link's inertia cannot
# do that (link 3's inertia about axis 3 would also enter m22 and m23, links 2 and 3 would enter
# m11), but an actuator rotor spinning about each joint axis does, so the I_i are modelled as
# motor rotor inertias with gear ratio 1 (reflected into M as N² J_m = I_i) and the links carry
# zero inertia tensors (point masses). I1 = I2 = I3 = 1 is the report's nominal parameter vector
# theta = [a1; a2; a3; I1; I2; I3; ...] = [1.25; 0.25; 0.5; 1; 1; 1; ...]; with these values
# M(0) = [3.5 0 0; 0 3.5 0.75; 0 0.75 1.25], the report's "Mhat".
# The link radii R1 = R2 = R3 = 0.05 of the report's assumptions appear in none of its equations
# and are not used. The turntable's mass (m1, "can be ignored") sits on axis 1 and has no effect.
# The report's g is not given numerically; 9.81 is consistent with its Ghat = [0; 20; 5]
# (= [0; 2g; g/2] rounded).

name: puma3_simplified
convention: dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  l: 1                         # common link length
  m: 1                         # common link mass
  I: 1                         # common joint-axis inertia (report's I1 = I2 = I3)
  l1: l                        # column height (turntable)
  l2: l                        # boom
  l3: l                        # arm
  m1: m                        # turntable
  m2: m                        # boom
  m3: m                        # arm
  r1: l1 / 2                   # COM of the turntable, below the shoulder on axis 1
  r2: l2 / 2                   # COM of the boom, from axis 2
  r3: l3 / 2                   # COM of the arm, from axis 3
  I1: I
  I2: I
  I3: I

joints:
  - name: q1
    type: revolute
    dh: {a: 0, alpha: 90deg, d: l1, offset: 90deg}
    motor: {gear_ratio: 1, rotor_inertia: I1}
  - name: q2
    type: revolute
    dh: {a: l2, alpha: 0, d: 0, offset: 0}
    motor: {gear_ratio: 1, rotor_inertia: I2}
  - name: q3
    type: revolute
    dh: {a: l3, alpha: 0, d: 0, offset: 0}
    motor: {gear_ratio: 1, rotor_inertia: I3}

links:
  # Frame 1 is at the shoulder (height l1) with y1 = base z, so the turntable's COM, r1 below
  # the shoulder on axis 1, is at y1 = -r1.
  - name: turntable
    mass: m1
    com: [0, -r1, 0]
    inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0, about: com}
  # Frames 2 and 3 are at the distal ends (elbow, tip), x along the link.
  - name: boom
    mass: m2
    com: [r2 - l2, 0, 0]
    inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0, about: com}
  - name: arm
    mass: m3
    com: [r3 - l3, 0, 0]
    inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0, about: com}

tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
