name: crs_arm
convention: dh
gravity: [0, 0, -9.8]
parameters:
  torque_unit: 6
  l1: 254mm
  l2: 254mm
  l3: 254mm
  p1: 0.0300
  p2: 0.0128
  p3: 0.0076
  p4: 0.0753
  p5: p3 / l2
  m1: 2 / torque_unit
  m2: 1.3 / torque_unit
  m3: 1.14 / torque_unit
  J1: 0.1 / torque_unit
  lc2: (p4 - m3*l2) / m2
  lc3: p5 / m3
  I2zz: p1 - m2*lc2*lc2 - m3*l2*l2
  I3zz: p2 - m3*lc3*lc3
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
  - name: column
    mass: m1
    com: [0, l1/2, 0]
    inertia: {xx: 0.7*J1, yy: J1, zz: 0.7*J1, xy: 0, xz: 0.05*J1, yz: 0, about: com}
  - name: upper_arm
    mass: m2
    com: [lc2 - l2, 0, 0]
    inertia: {xx: 0.3*I2zz, yy: 0.8*I2zz, zz: I2zz, xy: 0.02*I2zz, xz: -0.03*I2zz, yz: 0.01*I2zz}
  - name: forearm
    mass: m3
    com: [lc3 - l3, 0, 0]
    inertia: {xx: 0.3*I3zz, yy: 0.8*I3zz, zz: I3zz, xy: -0.02*I3zz, xz: 0.03*I3zz, yz: 0.01*I3zz}
tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
