# A mobile manipulator (issue 16): a UR3-class arm on an omnidirectional base that moves in the
# plane (models/urdf/mobile_ur3.urdf says what comes from where). base: planar puts the base's x, y
# and yaw before the arm's six joints: 9 coordinates, a serial chain.
urdf: urdf/mobile_ur3.urdf
base: planar
# Every optional kernel but closed-form IK: with the base's three joints the chain is redundant.
kernels: [jacobian, jacobian_tool, frame_jacobians, frame_jacobians_local, jacobian_dot, coriolis, center_of_mass,
          centroidal_momentum, forward_dynamics, inverse_dynamics_derivatives, forward_dynamics_derivatives, regressor]
