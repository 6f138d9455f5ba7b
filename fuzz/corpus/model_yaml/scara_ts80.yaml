name: scara_ts80
convention: mdh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  reach: 800mm
  l1: 420mm
  l2: reach - l1
  h1: 500mm
  stroke: 200mm
  m1: 8.0
  w1: 160mm
  t1: 100mm
  I1zz: m1 * (l1^2 + w1^2) / 12
  m2: 5.0
  w2: 120mm
  t2: 80mm
  I2zz: m2 * (l2^2 + w2^2) / 12
  m3: 1.2
  lq: 450mm
  rq: 12.5mm
  I3zz: m3 * rq^2 / 2
  m_flange: 0.6
  m_load: 2.0
  m4: m_flange + m_load
  rf: 40mm
  hf: 50mm
  c4: hf / 2
  I4zz: m4 * rf^2 / 2
joints:
  - name: j1
    type: revolute
    dh: {alpha: 0, a: 0, d: h1, offset: 0}
  - name: j2
    type: revolute
    dh: {alpha: 0, a: l1, d: 0, offset: 0}
  - name: j3
    type: prismatic
    dh: {alpha: pi, a: l2, theta: 0, offset: 0}
    limits: {position: [0, stroke]}
  - name: j4
    type: revolute
    dh: {alpha: 0, a: 0, d: 0, offset: 0}
links:
  - name: inner_arm
    mass: m1
    com: [l1 / 2, 0, 0]
    inertia: {xx: m1 * (w1^2 + t1^2) / 12, yy: m1 * (l1^2 + t1^2) / 12, zz: I1zz,
              xy: 0, xz: 0, yz: 0, about: com}
  - name: outer_arm
    mass: m2
    com: [l2 / 2, 0, 0]
    inertia: {xx: m2 * (w2^2 + t2^2) / 12, yy: m2 * (l2^2 + t2^2) / 12, zz: I2zz,
              xy: 0, xz: 0, yz: 0, about: com}
  - name: quill
    mass: m3
    com: [0, 0, -lq / 2]
    inertia: {xx: m3 * (3 * rq^2 + lq^2) / 12, yy: m3 * (3 * rq^2 + lq^2) / 12, zz: I3zz,
              xy: 0, xz: 0, yz: 0, about: com}
  - name: flange_load
    mass: m4
    com: [0, 0, c4]
    inertia: {xx: m4 * (3 * rf^2 + hf^2) / 12, yy: m4 * (3 * rf^2 + hf^2) / 12, zz: I4zz,
              xy: 0, xz: 0, yz: 0, about: com}
tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
