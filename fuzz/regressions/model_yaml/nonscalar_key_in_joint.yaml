name: one
convention: mdh
joints:
  - {name: q1, type: prismatic,!dh: {a: 1, alpha: -90deg, theta: 0.1, offset: 2}}
links:
  - {name: l1, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}
kernels: none
