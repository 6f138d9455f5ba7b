# A dual-arm torso (issue 16): two UR3-class arms on a torso turning about a vertical waist, on a
# fixed pedestal (models/urdf/dual_ur3.urdf says what comes from where). The whole tree: 13 joints,
# the arms branching at the torso, so M has the zeros between the two arms. The tool frame is the
# left arm's flange; the right one is frame::right_tool0.
urdf: urdf/dual_ur3.urdf
tree: true
tip: left_tool0
