# ODRI Solo-12 quadruped on a floating base (issue 16): the URDF written for gendyn from the robot's
# published description (models/urdf/solo12.urdf says what comes from where), with every branch and a
# free-flying base: q = (x, y, z, qx, qy, qz, qw, 12 joints), qd = (base twist, 12 joints).
# The tool frame is the front left foot; every foot is a frame (frame::FL_FOOT ... frame::HR_FOOT)
# with its Jacobian, for contacts.
urdf: urdf/solo12.urdf
tree: true
base: floating
tip: FL_FOOT
