# The shipped Solo-12 (models/solo12.yaml) in zero gravity, for the floating_zero_g example: the
# same URDF, every branch, a floating base, gravity off; only the kernels the example calls.
name: solo12_zero_g
urdf: ../../models/urdf/solo12.urdf
tree: true
base: floating
tip: FL_FOOT
gravity: [0, 0, 0]
kernels: [forward_dynamics, center_of_mass, centroidal_momentum]
