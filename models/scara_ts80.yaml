# Stäubli TS80 SCARA (R R P R), after seed 001 ("Kinematic and Dynamic Model of Robot").
#
# Kinematics: the document's own frame assignment, which is Craig's modified DH convention (its
# Appendix A transforms are T01 = Tz(h1) Rz(θ1), T12 = Tx(l1) Rz(θ2), T23 = Rx(π) Tx(l2) Tz(d3),
# T34 = Rz(θ4), i.e. A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)):
#
#    i | α_{i-1} | a_{i-1} | d_i  | θ_i
#    1 |    0    |    0    |  h1  | θ1
#    2 |    0    |   l1    |  0   | θ2
#    3 |    π    |   l2    |  d3  | 0
#    4 |    0    |    0    |  0   | θ4
#
# Frame 4 is the document's end-effector frame (TS04), so the tool transform is the identity.
# The base frame has z up: pz = h1 - d3, the quill descends as d3 grows. Joint variables are the
# document's θ1, θ2, d3, θ4 directly (all offsets 0).
#
# Numbers. The document leaves every length and mass symbolic; its data tables give only
# reach 800 mm, stroke 200 or 400 mm, nominal load 2 kg, maximum load 8 kg (the angular ranges
# of Table 2 are lost in the OCR). Everything below that is not one of those figures is an
# assumption of this model, chosen to be plausible for a robot of this size:
#   * l1 + l2 = 800 mm (the reach); the split 420/380 mm is assumed, and deliberately unequal so
#     that tests can tell l1 from l2;
#   * h1 (height of the arm plane above the base frame) = 500 mm, assumed;
#   * the 200 mm stroke variant; no angular limits (not legible in the document);
#   * all masses and the link cross-sections, assumed; the nominal 2 kg load is carried at the
#     flange (link 4).
#
# Inertia. The document's Newton–Euler run (Appendix C) uses zero inertia tensors (point masses)
# and COM vectors P1c1 = (0,0,h1/2), P2c2 = (L1/2,0,0), P3c3 = (L2/2,0,0), P4c4 = (0,0,-d3/2):
# each vector is the midpoint of the segment that ENDS at frame i, but it is attached to frame i,
# which places the inner-arm mass half an arm beyond the elbow and the quill mass beyond the end
# of the outer arm. This model keeps the intent (each segment's COM at its middle) and attaches
# each segment to the frame that actually carries it: the inner arm (document's m2) to frame 1,
# the outer arm (document's m3) to frame 2, the quill (document's m4) to frame 3, the rotating
# flange + load to frame 4; the base column (document's m1) does not move and is not a link.
# Full inertia tensors are chosen (the document gives none): the arms are uniform boxes, the
# quill and the flange + load are solid cylinders about the joint axis. Products of inertia are 0
# because each body is symmetric about its frame's axes.

name: scara_ts80
convention: mdh
gravity: [0, 0, -g]            # the document's g along -z0 (its Appendix C uses v̇0 = (0,0,-g),
                               # a sign slip: gravity is included by accelerating the base UP)
parameters:
  g: 9.81

  # geometry
  reach: 800mm                 # document, Table 1
  l1: 420mm                    # inner arm, axis 1 to axis 2 (assumed split of the reach)
  l2: reach - l1               # outer arm, axis 2 to axis 3/4 (380 mm)
  h1: 500mm                    # arm plane above the base frame (assumed)
  stroke: 200mm                # document, Table 1 (the 200 mm variant)

  # inner arm (link 1): uniform box l1 x w1 x t1, COM at mid-length
  m1: 8.0
  w1: 160mm
  t1: 100mm
  I1zz: m1 * (l1^2 + w1^2) / 12
  # outer arm (link 2): uniform box l2 x w2 x t2, COM at mid-length
  m2: 5.0
  w2: 120mm
  t2: 80mm
  I2zz: m2 * (l2^2 + w2^2) / 12
  # quill / ball-screw spline shaft (link 3): solid cylinder, length lq, radius rq, its lower
  # end at the origin of frame 3 (frame 3's z points down, so the COM is at z = -lq/2)
  m3: 1.2
  lq: 450mm
  rq: 12.5mm
  I3zz: m3 * rq^2 / 2
  # flange + nominal load (link 4): solid cylinder, radius rf, height hf, COM c4 below the flange
  m_flange: 0.6
  m_load: 2.0                  # document, Table 1: nominal load capacity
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
