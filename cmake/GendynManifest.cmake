# The files gendyn writes for a model named @NAME@, sorted as its depfile lists them. Written by
# `gendyn --manifest` from the kernel registry (gendyn/src/kernels/registry.cpp); do not edit:
# the test manifest_is_current keeps it so. gendyn_add_model() reads it (GendynAddModel.cmake).
set(GENDYN_MODEL_FILES
    @NAME@.hpp
    @NAME@_batch.cpp
    @NAME@_batch.hpp
    @NAME@_centroidal.cpp
    @NAME@_centroidal.hpp
    @NAME@_dynamics.cpp
    @NAME@_dynamics.hpp
    @NAME@_eigen.hpp
    @NAME@_forward_dynamics.cpp
    @NAME@_forward_dynamics.hpp
    @NAME@_inverse_dynamics.cpp
    @NAME@_inverse_dynamics.hpp
    @NAME@_kinematics.cpp
    @NAME@_kinematics.hpp
    @NAME@_model.hpp
    @NAME@_regressor.cpp
    @NAME@_regressor.hpp
    @NAME@_transforms.cpp
    @NAME@_transforms.hpp)
