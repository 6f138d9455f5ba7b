# The one-link experiment of the technical report "Prototyping a Robotic Manipulator and
# Controller" (section 6): one revolute link, physically a DC motor driving a load, with dynamics
#   tau = Izz * theta_dd + f * theta_d
# The joint axis is vertical and gravity points along -z, so the load turns in a horizontal
# plane: no gravity term, and (one joint about a fixed axis) no Coriolis/centrifugal term.
#
# Motor data (section 6.1): L = 13.4e-3 H, R = 4.96 ohm, K_E = 0.147 V/(rad/s). The OCR prints
# K_T = "20.8 oz.in.sec^2", which is not a torque constant's unit. For a DC motor in SI units
# K_T [N m/A] = K_E [V s/rad] = 0.147, and 20.8 oz.in = 0.14688 N m, so the intended value is
# K_T = 20.8 oz.in/A (the "sec^2" is an OCR artefact): torque_constant = 20.8 * ozin below.
# The report gives no rotor inertia or gearing: the motor drives the load directly (gear ratio
# 1, the report's voltage law uses the link speed as the motor speed) and J_m is an assumed
# value typical of a motor of this size. The total inertia about the axis is IZZ + N^2 * J_m.
name: one_link_motor
convention: mdh
gravity: [0, 0, -GRAVITY]
parameters:
  GRAVITY: 9.81
  rho: 2700                      # kg/m^3, aluminium
  # the load: a bar of length L1 clamped to the shaft, its centre of mass at 0.5 L1 on x1; it is
  # bolted slightly askew (principal axes tilted about y1), so it has a product of inertia xz,
  # which must not show up in the joint torque.
  L1: 200mm
  w1: 30mm
  h1: 10mm
  M1: rho * L1 * w1 * h1
  P1: M1 * (w1^2 + h1^2) / 12    # principal moments about the centre of mass
  P2: M1 * (L1^2 + h1^2) / 12
  P3: M1 * (L1^2 + w1^2) / 12
  tilt1: 5deg
  rc: 0.5 * L1                   # centre-of-mass distance from the axis
  # tensor about the joint origin (parallel-axis theorem applied to Ry(tilt1) diag(P1,P2,P3))
  IXX: P1 * cos(tilt1)^2 + P3 * sin(tilt1)^2
  IYY: P2 + M1 * rc^2
  IZZ: P1 * sin(tilt1)^2 + P3 * cos(tilt1)^2 + M1 * rc^2   # the report's Izz (about the axis)
  IXZ: (P1 - P3) * sin(tilt1) * cos(tilt1)   # Craig's product of inertia (integral of x*z dm)
  f: 2.0e-3                      # viscous friction, N m s/rad
  # motor
  ozin: 0.028349523125 * 9.80665 * 0.0254   # 1 oz.in in N m
  KT: 20.8 * ozin                # N m/A  (= 0.14688, consistent with K_E)
  KE: 0.147                      # V s/rad
  Rm: 4.96                       # ohm
  Lm: 13.4e-3                    # H
  Jm: 4.0e-5                     # kg m^2, rotor (assumed; not in the report)
  N: 1                           # direct drive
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
