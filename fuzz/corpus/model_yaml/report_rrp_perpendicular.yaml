name: report_rrp_perpendicular
convention: mdh
gravity: [0, -GRAVITY, 0]
parameters:
  GRAVITY: 9.81
  rho: 2700
  M1: 1.5
  R1: 60mm
  H1: 80mm
  IXX: M1 * (3 * R1^2 + H1^2) / 12
  IYY: IXX
  IZZ: M1 * R1^2 / 2
  L2: 300mm
  w2: 40mm
  h2: 30mm
  A2: L2 - 20mm
  M2: rho * L2 * w2 * h2
  J1: M2 * (w2^2 + h2^2) / 12
  J2: M2 * (L2^2 + h2^2) / 12
  J3: M2 * (L2^2 + w2^2) / 12
  skew2_x: -8deg
  skew2_z: 5deg
  J23: J2 * cos(skew2_x)^2 + J3 * sin(skew2_x)^2
  JXX: J1 * cos(skew2_z)^2 + J23 * sin(skew2_z)^2
  JYY: J1 * sin(skew2_z)^2 + J23 * cos(skew2_z)^2
  JZZ: J2 * sin(skew2_x)^2 + J3 * cos(skew2_x)^2
  JXY: (J23 - J1) * sin(skew2_z) * cos(skew2_z)
  JXZ: (J2 - J3) * sin(skew2_z) * sin(skew2_x) * cos(skew2_x)
  JYZ: (J3 - J2) * cos(skew2_z) * sin(skew2_x) * cos(skew2_x)
  L3: 220mm
  w3: 25mm
  h3: 20mm
  C4: L3 + 20mm
  M3: rho * L3 * w3 * h3
  K1: M3 * (h3^2 + L3^2) / 12
  K2: M3 * (w3^2 + L3^2) / 12
  K3: M3 * (w3^2 + h3^2) / 12
  skew3_x: 4deg
  skew3_z: -15deg
  K23: K2 * cos(skew3_x)^2 + K3 * sin(skew3_x)^2
  KXX: K1 * cos(skew3_z)^2 + K23 * sin(skew3_z)^2
  KYY: K1 * sin(skew3_z)^2 + K23 * cos(skew3_z)^2
  KZZ: K2 * sin(skew3_x)^2 + K3 * cos(skew3_x)^2
  KXY: (K23 - K1) * sin(skew3_z) * cos(skew3_z)
  KXZ: (K2 - K3) * sin(skew3_z) * sin(skew3_x) * cos(skew3_x)
  KYZ: (K3 - K2) * cos(skew3_z) * sin(skew3_x) * cos(skew3_x)
  f1: 0.08
  f2: 0.10
  f3: 4.0
joints:
  - name: T1
    type: revolute
    dh: {a: 0, alpha: 0, d: 0, offset: 0}
    limits: {position: [-170deg, 170deg], velocity: 3.0, effort: 20}
    friction: {viscous: f1, coulomb: 0.05}
  - name: T2
    type: revolute
    dh: {a: 0, alpha: 90deg, d: 0, offset: 0}
    limits: {position: [-120deg, 120deg], velocity: 3.0, effort: 15}
    friction: {viscous: f2, coulomb: [0.06, -0.05]}
  - name: D3
    type: prismatic
    dh: {a: A2, alpha: -90deg, theta: 0, offset: 0}
    limits: {position: [0, 150mm], velocity: 0.5, effort: 60}
    friction: {viscous: [f3, 3.6], coulomb: [1.2, -1.0], band: {velocity: 0.01, slope: 124}}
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
    com: [0, 0, C4 - 0.5 * L3]
    inertia: {xx: KXX, yy: KYY, zz: KZZ, xy: -KXY, xz: -KXZ, yz: -KYZ, about: com}
tool:
  xyz: [0, 0, C4]
  rpy: [0, 0, 0]
