# The shipped Solo-12 (models/solo12.yaml) for the quadruped_stand example: the same URDF, every
# branch, a floating base, gravity on; the kernels the plant and the whole-body controller call.
# frame_jacobians_dot gives every foot's J̇q̇ (the contact constraint's drift term).
name: solo12_stand
urdf: ../../models/urdf/solo12.urdf
tree: true
base: floating
tip: FL_FOOT
kernels: [forward_dynamics, frame_jacobians, frame_jacobians_dot, center_of_mass, centroidal_momentum]
