cmake_minimum_required(VERSION 3.25)
project(gendyn VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Robot description -> specialised C++ kinematics and dynamics kernels")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Release by default, only when gendyn is the project being built: as a subproject the build type
# is the enclosing project's to choose (and to leave empty).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GENDYN_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(GendynWarnings)

# libFuzzer targets (fuzz/): a separate clang build directory, everything instrumented
# (scripts/fuzz.sh, fuzz/README.md). Off by default: a normal build is untouched.
option(GENDYN_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments the whole build)" OFF)
if(GENDYN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GENDYN_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(gendyn)
add_subdirectory(runtime)

# gendyn_add_model() for this build (the installed package ships the same file).
set(GENDYN_EXECUTABLE_TARGET gendyn::gendyn)
include(GendynAddModel)
include(GendynAddPythonModule)

if(GENDYN_FUZZ)
  add_subdirectory(fuzz)
endif()

if(GENDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install + find_package(gendyn) export: the generator (gendyn::gendyn), gendyn_add_model(),
# gendyn_add_python_module(), and the runtime the kernels are for (gendyn::runtime, headers under
# include/runtime/, and gendyn::runtime_comedi where libcomedi was found). A project that adds gendyn with
# add_subdirectory installs none of it unless it asks (GENDYN_INSTALL=ON).
option(GENDYN_INSTALL "Install gendyn and export its package (find_package(gendyn))" ${PROJECT_IS_TOP_LEVEL})
if(GENDYN_INSTALL)
  include(CMakePackageConfigHelpers)
  set(GENDYN_INSTALL_TARGETS gendyn gendyn_runtime)
  if(TARGET gendyn_runtime_comedi)
    list(APPEND GENDYN_INSTALL_TARGETS gendyn_runtime_comedi)
  endif()
  install(TARGETS ${GENDYN_INSTALL_TARGETS} EXPORT gendynTargets
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT gendynTargets NAMESPACE gendyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gendyn)
  configure_package_config_file(cmake/gendynConfig.cmake.in ${PROJECT_BINARY_DIR}/gendynConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gendyn)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/gendynConfigVersion.cmake COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/gendynConfig.cmake ${PROJECT_BINARY_DIR}/gendynConfigVersion.cmake
                cmake/GendynAddModel.cmake cmake/GendynManifest.cmake cmake/GendynAddPythonModule.cmake cmake/gendyn_python_module.cpp.in
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gendyn)
endif()

option(GENDYN_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
if(GENDYN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

option(GENDYN_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
if(GENDYN_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
