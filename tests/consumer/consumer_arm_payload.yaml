# The consumer test's URDF arm with a payload in the hand as a runtime parameter (a YAML model on a
# URDF): gendyn_add_model must regenerate it when the URDF changes, not only when this file does.
urdf: consumer_arm.urdf
name: consumer_arm_payload
parameters: {payload: 0.25, m3: 0.8 + payload}
symbolic: [payload]
joints:
  - name: elbow
    motor: {gear_ratio: 50, rotor_inertia: 2e-6}
links:
  - name: forearm
    mass: m3
