name: puma3_simplified
convention: dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  l: 1
  m: 1
  I: 1
  l1: l
  l2: l
  l3: l
  m1: m
  m2: m
  m3: m
  r1: l1 / 2
  r2: l2 / 2
  r3: l3 / 2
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
  - name: turntable
    mass: m1
    com: [0, -r1, 0]
    inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0, about: com}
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
