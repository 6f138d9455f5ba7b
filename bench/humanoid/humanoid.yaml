# The humanoid of bench_floating (issue 16): PAL Robotics' TALOS, 30 joints (legs 2 x 6, torso 2,
# head 2, arms 2 x 7) on a free-flying pelvis (humanoid.urdf says what comes from where and what
# was simplified): q = (x, y, z, qx, qy, qz, qw, 30 joints), qd = (base twist, 30 joints).
# The tool frame is the left sole; the other sole and the grippers are frames too.
urdf: humanoid.urdf
tree: true
base: floating
tip: left_sole_link
kernels: [forward_dynamics, bias]
