name: one_link_motor
convention: mdh
gravity: [0, 0, -GRAVITY]
parameters:
  GRAVITY: 9.81
  rho: 2700
  L1: 200mm
  w1: 30mm
  h1: 10mm
  M1: rho * L1 * w1 * h1
  P1: M1 * (w1^2 + h1^2) / 12
  P2: M1 * (L1^2 + h1^2) / 12
  P3: M1 * (L1^2 + w1^2) / 12
  tilt1: 5deg
  rc: 0.5 * L1
  IXX: P1 * cos(tilt1)^2 + P3 * sin(tilt1)^2
  IYY: P2 + M1 * rc^2
  IZZ: P1 * sin(tilt1)^2 + P3 * cos(tilt1)^2 + M1 * rc^2
  IXZ: (P1 - P3) * sin(tilt1) * cos(tilt1)
  f: 2.0e-3
  ozin: 0.028349523125 * 9.80665 * 0.0254
  KT: 20.8 * ozin
  KE: 0.147
  Rm: 4.96
  Lm: 13.4e-3
  Jm: 4.0e-5
  N: 1
joints:
  - name: theta
    type: revolute
    dh: {a: 0, alpha: 0, d: 0, offset: 0}
    limits: {velocity: 30, effort: 1.5}
    friction: {viscous: f}
    motor: {gear_ratio: N, rotor_inertia: Jm, torque_constant: KT, back_emf: KE,
            resistance: Rm, inductance: Lm}
links:
  - name: load
    mass: M1
    com: [rc, 0, 0]
    inertia: {xx: IXX, yy: IYY, zz: IZZ, xy: 0, xz: -IXZ, yz: 0, about: origin}
tool:
  xyz: [L1, 0, 0]
  rpy: [0, 0, 0]
