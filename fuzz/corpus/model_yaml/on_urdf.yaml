urdf: ur3.urdf
tip: tool0
name: ur3_payload
parameters: {payload: 0.5, m6: 0.261 + payload}
symbolic: [payload]
gravity: [0, 0, -9.81]
kernels: [jacobian, coriolis]
joints:
  - name: elbow
    friction: {viscous: 0.2, coulomb: 0.1, band: 0.05}
    motor: {gear_ratio: 100, rotor_inertia: 3e-6}
    limits: {effort: 20}
links:
  - name: wrist_3
    mass: m6
    com: [0, 0, 0.01]
    inertia: {xx: 1e-4, yy: 1e-4, zz: 1e-4, about: origin}
tool: {xyz: [0, 0, 0.1], rpy: [0, 0, 90deg]}
