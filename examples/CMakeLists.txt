# The classic experiments of the source documents, runnable. Each is also a CTest test labelled
# `example` that writes its CSV files under <build>/examples/<example>/ and checks a physical
# outcome (its exit status); the test example_plots draws them (scripts/plot_examples.py).
# report_rrr without friction: its Coulomb steps at zero velocity would add an error floor of
# their own, and this experiment is about what the update rate costs.
gendyn_add_model(gendyn_example_model_report_rrr_nofriction ${PROJECT_SOURCE_DIR}/models/report_rrr.yaml
                 NAME report_rrr_nofriction EXTRA_ARGS --no-friction
                 OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/report_rrr_nofriction)

gendyn_add_model(gendyn_example_model_puma3_simplified ${PROJECT_SOURCE_DIR}/models/puma3_simplified.yaml
                 NAME puma3_simplified OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/puma3_simplified)
gendyn_add_model(gendyn_example_model_one_link_motor ${PROJECT_SOURCE_DIR}/models/one_link_motor.yaml
                 NAME one_link_motor OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/one_link_motor)

function(gendyn_example name model)
  add_executable(example_${name} ${name}/main.cpp)
  target_include_directories(example_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(example_${name} PRIVATE gendyn::runtime gendyn::core gendyn_example_model_${model})
  target_compile_definitions(example_${name} PRIVATE GENDYN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  gendyn_warnings(example_${name})
  if(GENDYN_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND example_${name} ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(example_${name} PROPERTIES LABELS example TIMEOUT 300 FIXTURES_SETUP example_${name})
    set_property(GLOBAL APPEND PROPERTY GENDYN_EXAMPLES ${name})
  endif()
endfunction()

gendyn_example(update_rate report_rrr_nofriction)
gendyn_example(one_link_motor one_link_motor)
gendyn_example(simulated_loop puma3_simplified)
gendyn_example(puma_controllers puma3_simplified)

# UR3 pick-and-place (seed 004): minimum-snap cycle in the 5.7 s budget, actuator sizing.
# BATCH: mppi_ur3 runs its rollouts through ur3::batch::forward_dynamics.
gendyn_add_model(gendyn_example_model_ur3 ${PROJECT_SOURCE_DIR}/models/ur3.yaml
                 NAME ur3 OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/ur3 BATCH)
gendyn_example(ur3_pick_place ur3)

# Sampling-based MPC (MPPI) of the UR3 tracking a joint-space reference: K rollouts a cycle, each
# horizon step of all of them one call of the batched forward dynamics.
gendyn_example(mppi_ur3 ur3)

# CRS arm lab (seed 003): PD + feedforward vs computed torque, friction compensated, normal and
# heavy end-effector. The controller holds the nominal model while the plant may be the heavy
# one, so the program links both generated models (one namespace each).
gendyn_add_model(gendyn_example_model_crs_arm ${PROJECT_SOURCE_DIR}/models/crs_arm.yaml
                 NAME crs_arm OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/crs_arm)
gendyn_add_model(gendyn_example_model_crs_arm_heavy ${PROJECT_SOURCE_DIR}/models/crs_arm_heavy.yaml
                 NAME crs_arm_heavy OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/crs_arm_heavy)
gendyn_example(crs_arm crs_arm)
target_link_libraries(example_crs_arm PRIVATE gendyn_example_model_crs_arm_heavy)

# Seed 002's second controller family: passivity-based, robust inverse dynamics, impedance and
# parallel force/position control, and a Cartesian line through the DLS inverse kinematics.
gendyn_example(task_space_controllers puma3_simplified)

# Seed 002's adaptive controllers: adaptive passivity-based (Slotine–Li) and adaptive inverse
# dynamics on the base-parameter regressor, from a wrong initial estimate.
gendyn_example(adaptive_controllers puma3_simplified)

# A free-flying quadruped in zero gravity (issue 16): the centre of mass and the momentum must
# not notice the legs.
gendyn_add_model(gendyn_example_model_solo12_zero_g ${CMAKE_CURRENT_SOURCE_DIR}/floating_zero_g/solo12_zero_g.yaml
                 NAME solo12_zero_g OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/solo12_zero_g)
gendyn_example(floating_zero_g solo12_zero_g)

# The Solo-12 standing on a compliant ground, held by the whole-body controller (issue 16): the
# plant's and the controller's kernels, and the other three feet's J̇q̇ (each foot the tool of one
# more model, which has only its jacobian_dot).
gendyn_add_model(gendyn_example_model_solo12_stand ${CMAKE_CURRENT_SOURCE_DIR}/quadruped_stand/solo12_stand.yaml
                 NAME solo12_stand OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/gendyn/solo12_stand)
gendyn_example(quadruped_stand solo12_stand)

# The plots of every example, from its CSV files, with matplotlib (Debian's python3-matplotlib):
# PNG and SVG into <build>/examples/plots/; scripts/update_plots.sh puts them into docs/images/.
if(GENDYN_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(rc 1)
  if(Python3_Interpreter_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib, numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(rc EQUAL 0)
    get_property(examples GLOBAL PROPERTY GENDYN_EXAMPLES)
    list(TRANSFORM examples PREPEND example_ OUTPUT_VARIABLE fixtures)
    add_test(NAME example_plots COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/plot_examples.py
                                        ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plots ${examples})
    set_tests_properties(example_plots PROPERTIES LABELS example TIMEOUT 300 FIXTURES_REQUIRED "${fixtures}")
  else()
    message(STATUS "gendyn: no matplotlib for ${Python3_EXECUTABLE} (Debian: python3-matplotlib); the test 'example_plots' is skipped")
  endif()
endif()
