# Model 3 of the technical report "Prototyping a Robotic Manipulator and Controller" (section 7,
# Figure 14, Appendix A: dyn3Frm / dyn3Dyn): three revolute joints, an elbow arm (waist,
# shoulder, elbow). The report benchmarks this one because its dynamics are the most expensive.
#
# Kinematics, read off the report's transform list dyn3Frm (Craig's modified DH):
#   frame 1 = Rz(T1)
#   frame 2 = frame 1 * Rx(90deg) Rz(T2)
#   frame 3 = frame 2 * Tx(A2) Rz(T3)                     (elbow axis parallel to the shoulder's)
#   tool    = frame 3 * Tx(A3)
# so that e.g. the tool's T[2][3] = A3 cos T3 sin T2 + A3 cos T2 sin T3 + A2 sin T2, as printed.
# Link 2's centre of mass is 0.5 L2 along x2 and link 3's 0.5 L3 along x3 (the report's
# 0.5*L2*M2 and 0.5*L3*M3 terms).
#
# Gravity: the report's G[0] = (0.5 L2 M2 cos T2 + ...) GRAVITY cos T1 and
# G[2] = -0.5 L3 GRAVITY M3 sin T1 (...) are the derivatives of P = GRAVITY * sum(m_i * y_ci),
# i.e. gravity acts along -y of the base frame (joint 1's axis is horizontal).
#
# "Symbolic Robot" (report section 7.1): link 3 carries the payload, so its mass M3 is a runtime
# parameter (`symbolic: [M3]`). The payload is taken to sit at link 3's centre of mass, so it adds
# mass but no inertia about that point: K.. below depend on the bare bar's mass m3_bar only.
#
# Masses and inertias follow from the lengths and a density (report section 8.2); links 2 and 3
# are solid rectangular bars with principal axes skewed relative to the link frames, giving full
# tensors. I.. link 1, J.. link 2, K.. link 3; JXY etc. are Craig's products of inertia
# (integral of x*y dm), the tensor entries are their negatives (the report's "-JXY").
name: report_rrr
convention: mdh
gravity: [0, -GRAVITY, 0]
parameters:
  GRAVITY: 9.81
  rho: 2700                    # kg/m^3, aluminium
  # link 1: turntable hub on the joint-1 axis (only IZZ enters the dynamics)
  M1: 1.5
  R1: 60mm
  H1: 80mm
  IXX: M1 * (3 * R1^2 + H1^2) / 12
  IYY: IXX
  IZZ: M1 * R1^2 / 2
  # link 2 (upper arm): bar of length L2 along x2, elbow at its end
  L2: 300mm
  w2: 40mm
  h2: 30mm
  A2: L2
  M2: rho * L2 * w2 * h2
  J1: M2 * (w2^2 + h2^2) / 12
  J2: M2 * (L2^2 + h2^2) / 12
  J3: M2 * (L2^2 + w2^2) / 12
  skew2_x: 12deg               # principal axes = Rz(skew2_z) Rx(skew2_x) applied to frame 2
  skew2_z: 4deg
  J23: J2 * cos(skew2_x)^2 + J3 * sin(skew2_x)^2
  JXX: J1 * cos(skew2_z)^2 + J23 * sin(skew2_z)^2
  JYY: J1 * sin(skew2_z)^2 + J23 * cos(skew2_z)^2
  JZZ: J2 * sin(skew2_x)^2 + J3 * cos(skew2_x)^2
  JXY: (J23 - J1) * sin(skew2_z) * cos(skew2_z)
  JXZ: (J2 - J3) * sin(skew2_z) * sin(skew2_x) * cos(skew2_x)
  JYZ: (J3 - J2) * cos(skew2_z) * sin(skew2_x) * cos(skew2_x)
  # link 3 (forearm): bar of length L3 along x3, a 3 cm gripper beyond its end
  L3: 250mm
  w3: 30mm
  h3: 20mm
  A3: L3 + 30mm
  m3_bar: rho * L3 * w3 * h3
  payload: 250g
  M3: m3_bar + payload
  K1: m3_bar * (w3^2 + h3^2) / 12
  K2: m3_bar * (L3^2 + h3^2) / 12
  K3: m3_bar * (L3^2 + w3^2) / 12
  skew3_x: -10deg              # principal axes = Rz(skew3_z) Rx(skew3_x) applied to frame 3
  skew3_z: 6deg
  K23: K2 * cos(skew3_x)^2 + K3 * sin(skew3_x)^2
  KXX: K1 * cos(skew3_z)^2 + K23 * sin(skew3_z)^2
  KYY: K1 * sin(skew3_z)^2 + K23 * cos(skew3_z)^2
  KZZ: K2 * sin(skew3_x)^2 + K3 * cos(skew3_x)^2
  KXY: (K23 - K1) * sin(skew3_z) * cos(skew3_z)
  KXZ: (K2 - K3) * sin(skew3_z) * sin(skew3_x) * cos(skew3_x)
  KYZ: (K3 - K2) * cos(skew3_z) * sin(skew3_x) * cos(skew3_x)
  f1: 0.08                     # N m s/rad
  f2: 0.10
  f3: 0.06
symbolic: [M3]
joints:
  - name: T1
    type: revolute
    dh: {a: 0, alpha: 0, d: 0, offset: 0}
    limits: {position: [-170deg, 170deg], velocity: 3.0, effort: 20}
    friction: {viscous: f1, coulomb: 0.05, band: 0.02}
  - name: T2
    type: revolute
    dh: {a: 0, alpha: 90deg, d: 0, offset: 0}
    limits: {position: [-120deg, 120deg], velocity: 3.0, effort: 15}
    friction: {viscous: [f2, 0.09], coulomb: [0.06, -0.05]}
  - name: T3
    type: revolute
    dh: {a: A2, alpha: 0, d: 0, offset: 0}
    limits: {position: [-150deg, 150deg], velocity: 3.0, effort: 8}
    friction: {viscous: f3, coulomb: 0.04}
links:
  - name: link1
    mass: M1
    com: [0, 0, -0.5 * H1]
    inertia: {xx: IXX, yy: IYY, zz: IZZ, xy: 0, xz: 0, yz: 0, about: com}
  - name: link2
    mass: M2
    com: [0.5 * L2, 0, 0]
    inertia: {xx: JXX, yy: JYY, zz: JZZ, xy: -JXY, xz: -JXZ, yz: -JYZ, about: com}
  - name: link3
    mass: M3
    com: [0.5 * L3, 0, 0]
    inertia: {xx: KXX, yy: KYY, zz: KZZ, xy: -KXY, xz: -KXZ, yz: -KYZ, about: com}
tool:
  xyz: [A3, 0, 0]
  rpy: [0, 0, 0]
