cmake_minimum_required(VERSION 3.21)
project(deltaarray VERSION 0.1.0 DESCRIPTION "Control of delta-robot arrays" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(DELTAARRAY_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(DELTAARRAY_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(DELTAARRAY_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(DELTAARRAY_WITH_SIMBODY "Build the deltaarray::simbody target when Simbody is found" ON)
option(DELTAARRAY_WITH_MPI "Build the deltaarray::mpi target when MPI is found" ON)
option(DELTAARRAY_WITH_MUJOCO "Build the deltaarray::mujoco target when MuJoCo is found" ON)
option(DELTAARRAY_REQUIRE_MUJOCO "Fail the configuration when MuJoCo is not found" OFF)
option(DELTAARRAY_SANITIZE "Build our own targets with AddressSanitizer and UBSan" OFF)
option(DELTAARRAY_CORE_ONLY "Build only what depends on the core (Eigen) target" OFF)
option(DELTAARRAY_COMPILED_LIB
  "Build deltaarray::compiled (the heavy non-template code compiled once, core/compiled_lib.hpp) and our programs against it"
  OFF)
set(DELTAARRAY_CXX_STANDARD 17 CACHE STRING
  "C++ standard of our own tests/examples (17 or 20; those including Simbody stay 17)")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# ---- deltaarray::deltaarray: header-only core (Eigen only) -------------------------------
add_library(deltaarray INTERFACE)
add_library(deltaarray::deltaarray ALIAS deltaarray)
target_include_directories(deltaarray INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(deltaarray INTERFACE Eigen3::Eigen Threads::Threads)
target_compile_features(deltaarray INTERFACE cxx_std_17)
set(deltaarray_export_targets deltaarray)

# ---- deltaarray::compiled: the compiled mode (optional; core/compiled_lib.hpp) -----------
# A static library of src/*.cpp, which compile the definitions the headers hold in their
# compiled-mode sections once. Linking it defines DELTAARRAY_COMPILED_LIB for the program, so
# its translation units see only the declarations of that code.
if(DELTAARRAY_COMPILED_LIB)
  file(GLOB deltaarray_compiled_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
  add_library(deltaarray_compiled STATIC ${deltaarray_compiled_sources})
  add_library(deltaarray::compiled ALIAS deltaarray_compiled)
  set_target_properties(deltaarray_compiled PROPERTIES EXPORT_NAME compiled
    POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(deltaarray_compiled PUBLIC deltaarray)
  target_compile_definitions(deltaarray_compiled PUBLIC DELTAARRAY_COMPILED_LIB
    PRIVATE DELTAARRAY_COMPILING_LIB)
  list(APPEND deltaarray_export_targets deltaarray_compiled)
endif()

# ---- the physics engines ------------------------------------------------------------------
# Each engine's target defines DELTAARRAY_HAVE_<ENGINE>=1 for what links it and appends itself
# to deltaarray_engine_targets, which deltaarray::engines links (below).
set(deltaarray_engine_targets "")

# ---- deltaarray::simbody: the Simbody adapter (only when Simbody is found) --------------
set(DELTAARRAY_HAS_SIMBODY OFF)
if(DELTAARRAY_WITH_SIMBODY AND NOT DELTAARRAY_CORE_ONLY)
  find_package(Simbody 3.7 CONFIG QUIET)
  # libccd (Debian libccd-dev): the narrow phase of part-to-part contact
  # (deltaarray/simbody/part_contact.hpp), which Simbody 3.7 has no tracker for. Found through
  # pkg-config: libccd's own CMake config exports an unnamespaced target `ccd` and is not
  # installed where every distribution's find_package looks. GLOBAL, so that a project that
  # adds us with add_subdirectory sees the target deltaarray::simbody links.
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(deltaarray_ccd QUIET IMPORTED_TARGET GLOBAL ccd>=2.0)
  endif()
  if(Simbody_FOUND AND deltaarray_ccd_FOUND)
    set(DELTAARRAY_HAS_SIMBODY ON)
    add_library(deltaarray_simbody INTERFACE)
    add_library(deltaarray::simbody ALIAS deltaarray_simbody)
    set_target_properties(deltaarray_simbody PROPERTIES EXPORT_NAME simbody)
    # Simbody's headers are someone else's: include them as system headers so their
    # warnings never show in our builds or in our users'.
    target_include_directories(deltaarray_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
    target_link_libraries(deltaarray_simbody INTERFACE deltaarray SimTKsimbody SimTKmath SimTKcommon
      PkgConfig::deltaarray_ccd)
    target_compile_definitions(deltaarray_simbody INTERFACE DELTAARRAY_HAVE_SIMBODY=1)
    list(APPEND deltaarray_export_targets deltaarray_simbody)
    list(APPEND deltaarray_engine_targets deltaarray_simbody)
    message(STATUS "deltaarray: Simbody ${Simbody_VERSION} and libccd ${deltaarray_ccd_VERSION} "
      "found, deltaarray::simbody enabled")
  elseif(Simbody_FOUND)
    message(STATUS "deltaarray: Simbody found but libccd (pkg-config ccd >= 2.0, Debian "
      "libccd-dev) not, deltaarray::simbody disabled")
  else()
    message(STATUS "deltaarray: Simbody not found, deltaarray::simbody disabled")
  endif()
endif()

# ---- deltaarray::mpi: rollouts across the ranks of an MPI job (only when MPI is found) ----
set(DELTAARRAY_HAS_MPI OFF)
if(DELTAARRAY_WITH_MPI AND NOT DELTAARRAY_CORE_ONLY)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(DELTAARRAY_HAS_MPI ON)
    add_library(deltaarray_mpi INTERFACE)
    add_library(deltaarray::mpi ALIAS deltaarray_mpi)
    set_target_properties(deltaarray_mpi PROPERTIES EXPORT_NAME mpi)
    target_link_libraries(deltaarray_mpi INTERFACE deltaarray MPI::MPI_CXX)
    # We call MPI's C API only: keep the deprecated C++ bindings (and their warnings) out.
    target_compile_definitions(deltaarray_mpi INTERFACE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
    list(APPEND deltaarray_export_targets deltaarray_mpi)
    message(STATUS "deltaarray: MPI ${MPI_CXX_VERSION} found, deltaarray::mpi enabled")
  else()
    message(STATUS "deltaarray: MPI not found, deltaarray::mpi disabled")
  endif()
endif()

# ---- deltaarray::mujoco: the MuJoCo physics engine (only when MuJoCo is found) -----------
# cmake/FindMuJoCo.cmake, not MuJoCo's own package config: Debian's libmujoco-dev 2.2.2 ships
# one whose imported target names /usr/include/libqhull_r/, a directory no package provides,
# so every target linking it fails CMake's generate step.
set(DELTAARRAY_HAS_MUJOCO OFF)
if((DELTAARRAY_WITH_MUJOCO OR DELTAARRAY_REQUIRE_MUJOCO) AND NOT DELTAARRAY_CORE_ONLY)
  list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
  if(DELTAARRAY_REQUIRE_MUJOCO)
    find_package(MuJoCo 2.2 REQUIRED)
  else()
    find_package(MuJoCo 2.2 QUIET)
  endif()
  if(MuJoCo_FOUND)
    set(DELTAARRAY_HAS_MUJOCO ON)
    add_library(deltaarray_mujoco INTERFACE)
    add_library(deltaarray::mujoco ALIAS deltaarray_mujoco)
    set_target_properties(deltaarray_mujoco PROPERTIES EXPORT_NAME mujoco)
    target_link_libraries(deltaarray_mujoco INTERFACE deltaarray MuJoCo::MuJoCo)
    target_compile_definitions(deltaarray_mujoco INTERFACE DELTAARRAY_HAVE_MUJOCO=1)
    list(APPEND deltaarray_export_targets deltaarray_mujoco)
    list(APPEND deltaarray_engine_targets deltaarray_mujoco)
    message(STATUS "deltaarray: MuJoCo ${MuJoCo_VERSION} found, deltaarray::mujoco enabled")
  else()
    message(STATUS "deltaarray: MuJoCo not found, deltaarray::mujoco disabled")
  endif()
endif()

# ---- deltaarray::engines: every engine found, chosen by name at run time -----------------
# deltaarray/engines/engines.hpp (withEngine, the engines' names) includes each engine whose
# macro the linked targets define, so it needs every engine's target: this one links them all.
# It exists when at least one engine was found.
if(deltaarray_engine_targets)
  add_library(deltaarray_engines INTERFACE)
  add_library(deltaarray::engines ALIAS deltaarray_engines)
  set_target_properties(deltaarray_engines PROPERTIES EXPORT_NAME engines)
  target_link_libraries(deltaarray_engines INTERFACE ${deltaarray_engine_targets})
  list(APPEND deltaarray_export_targets deltaarray_engines)
  string(REPLACE "deltaarray_" "" engine_names "${deltaarray_engine_targets}")
  list(JOIN engine_names ", " engine_names)
  message(STATUS "deltaarray: deltaarray::engines enabled (${engine_names})")
endif()

# ---- install and package config ---------------------------------------------------------
install(TARGETS ${deltaarray_export_targets} EXPORT deltaarrayTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(DELTAARRAY_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/deltaarray)
install(EXPORT deltaarrayTargets NAMESPACE deltaarray:: DESTINATION ${DELTAARRAY_CONFIG_DIR})
configure_package_config_file(cmake/deltaarrayConfig.cmake.in
  ${PROJECT_BINARY_DIR}/deltaarrayConfig.cmake INSTALL_DESTINATION ${DELTAARRAY_CONFIG_DIR})
# Header-only, any architecture may use it; with the compiled mode's library only its own.
set(deltaarray_arch_independent ARCH_INDEPENDENT)
if(DELTAARRAY_COMPILED_LIB)
  set(deltaarray_arch_independent "")
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/deltaarrayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ${deltaarray_arch_independent})
install(FILES ${PROJECT_BINARY_DIR}/deltaarrayConfig.cmake
  ${PROJECT_BINARY_DIR}/deltaarrayConfigVersion.cmake cmake/FindMuJoCo.cmake
  DESTINATION ${DELTAARRAY_CONFIG_DIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/deltaarray)

# ---- our own programs ---------------------------------------------------------------------
if(DELTAARRAY_BUILD_TESTS OR DELTAARRAY_BUILD_BENCHMARKS OR DELTAARRAY_BUILD_EXAMPLES)
  include(cmake/DeltaarrayTargets.cmake)
endif()
if(DELTAARRAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DELTAARRAY_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DELTAARRAY_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
