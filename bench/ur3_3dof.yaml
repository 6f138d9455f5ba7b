# The first three joints of models/ur3.yaml (shoulder_pan, shoulder_lift, elbow) and their links,
# copied unchanged, for bench_peers only: the "first three joints" of the UR3-class arm. The arm
# ends at frame 3 (the elbow link's DH frame); no tool offset. See models/ur3.yaml for the sources
# of the numbers. Keep the two files in step if ur3.yaml's first three rows change.
name: ur3_3dof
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
tool:
  xyz: [0, 0, 0]
  rpy: [0, 0, 0]
