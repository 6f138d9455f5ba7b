# Test model for generation time (tracker issue 14): a 5-joint serial chain with general geometry,
# no right-angle or zero twists (modified DH alphas in radians), non-zero a and d, link inertias with
# products of inertia, and a tool with a generic orientation. Not a real robot: every simplification
# the derivation gets from special geometry is absent, so expansion-based stages grow as fast as they can.
name: general5
convention: mdh
gravity: [0, 0, -9.81]
joints:
  - name: j1
    type: revolute
    dh: {a: 0.05, alpha: 0.3, d: 0.25, offset: 0}
    limits: {position: [-3, 3], velocity: 3, effort: 100}
  - name: j2
    type: revolute
    dh: {a: 0.32, alpha: 1.1, d: 0.04, offset: 0.2}
    limits: {position: [-3, 3], velocity: 3, effort: 100}
  - name: j3
    type: revolute
    dh: {a: 0.28, alpha: -0.7, d: -0.03, offset: 0}
    limits: {position: [-3, 3], velocity: 3, effort: 100}
  - name: j4
    type: revolute
    dh: {a: 0.04, alpha: 0.9, d: 0.22, offset: -0.4}
    limits: {position: [-3, 3], velocity: 3, effort: 100}
  - name: j5
    type: revolute
    dh: {a: 0.06, alpha: -1.2, d: 0.05, offset: 0}
    limits: {position: [-3, 3], velocity: 3, effort: 100}
links:
  - name: l1
    mass: 3.1
    com: [0.01, -0.02, 0.03]
    inertia: {xx: 0.062, yy: 0.0558, zz: 0.0372, xy: 0.0031, xz: -0.00248, yz: 0.00155, about: com}
  - name: l2
    mass: 4.2
    com: [0.02, -0.015, 0.026]
    inertia: {xx: 0.084, yy: 0.0756, zz: 0.0504, xy: 0.0042, xz: -0.00336, yz: 0.0021, about: com}
  - name: l3
    mass: 2.7
    com: [0.03, -0.01, 0.022]
    inertia: {xx: 0.054, yy: 0.0486, zz: 0.0324, xy: 0.0027, xz: -0.00216, yz: 0.00135, about: com}
  - name: l4
    mass: 1.6
    com: [0.04, -0.005, 0.018]
    inertia: {xx: 0.032, yy: 0.0288, zz: 0.0192, xy: 0.0016, xz: -0.00128, yz: 0.0008, about: com}
  - name: l5
    mass: 1.1
    com: [0.05, 0, 0.014]
    inertia: {xx: 0.022, yy: 0.0198, zz: 0.0132, xy: 0.0011, xz: -0.00088, yz: 0.00055, about: com}
tool:
  xyz: [0.03, -0.02, 0.06]
  rpy: [0.5, -0.3, 1.2]
