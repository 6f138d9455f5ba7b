name: ur3
convention: dh
gravity: [0, 0, -9.81]
joints:
  - name: shoulder_pan
    type: revolute
    dh: {a: 0, alpha: 90deg, d: 0.1519, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: 2.11, effort: 330}
  - name: shoulder_lift
    type: revolute
    dh: {a: -0.2436, alpha: 0, d: 0, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: pi, effort: 56}
  - name: elbow
    type: revolute
    dh: {a: -0.2132, alpha: 0, d: 0, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: pi, effort: 28}
  - name: wrist_1
    type: revolute
    dh: {a: 0, alpha: 90deg, d: 0.11235, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: 2*pi, effort: 12}
  - name: wrist_2
    type: revolute
    dh: {a: 0, alpha: -90deg, d: 0.08535, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: 2*pi, effort: 12}
  - name: wrist_3
    type: revolute
    dh: {a: 0, alpha: 0, d: 0.0819, offset: 0}
    limits: {position: [-2*pi, 2*pi], velocity: 2*pi, effort: 12}
links:
  - name: shoulder
    mass: 1.98
    com: [0, -0.02, 0]
    inertia: {xx: 0.2837, yy: 0.2837, zz: 0.5569, xy: 0, xz: 0, yz: 0, about: com}
  - name: upper_arm
    mass: 3.4445
    com: [0.13, 0, 0.1157]
    inertia: {xx: 0.5015, yy: 0.5015, zz: 0.9689, xy: 0, xz: 0, yz: 0, about: com}
  - name: forearm
    mass: 1.437
    com: [0.05, 0, 0.0238]
    inertia: {xx: 0.2075, yy: 0.2075, zz: 0.2075, xy: 0, xz: 0, yz: 0, about: com}
  - name: wrist_1
    mass: 0.871
    com: [0, 0, 0.01]
    inertia: {xx: 0.1235, yy: 0.1235, zz: 0.1235, xy: 0, xz: 0, yz: 0, about: com}
  - name: wrist_2
    mass: 0.805
    com: [0, 0, 0.01]
    inertia: {xx: 0.1145, yy: 0.1145, zz: 0.1142, xy: 0, xz: 0, yz: 0, about: com}
  - name: wrist_3
    mass: 0.261
    com: [0, 0, -0.02]
    inertia: {xx: 0.0067, yy: 0.0067, zz: 0.0067, xy: 0, xz: 0, yz: 0, about: com}
tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
