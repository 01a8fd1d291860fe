# FindMuJoCo: MuJoCo's C library and headers, as the imported target MuJoCo::MuJoCo.
#
# Sets MuJoCo_FOUND, MuJoCo_VERSION (from mjVERSION_HEADER in mujoco.h, e.g. 222 -> 2.2.2),
# MuJoCo_INCLUDE_DIR and MuJoCo_LIBRARY (both cache entries: set them to use another copy).
#
# MuJoCo's own package config is not used: the one Debian's libmujoco-dev 2.2.2 installs
# gives its target the include directory /usr/include/libqhull_r/, which no package
# provides, and CMake refuses to generate any target that links it.
find_path(MuJoCo_INCLUDE_DIR mujoco/mujoco.h DOC "Directory holding mujoco/mujoco.h")
find_library(MuJoCo_LIBRARY NAMES mujoco DOC "The MuJoCo library")

if(MuJoCo_INCLUDE_DIR AND EXISTS ${MuJoCo_INCLUDE_DIR}/mujoco/mujoco.h)
  file(STRINGS ${MuJoCo_INCLUDE_DIR}/mujoco/mujoco.h mujoco_version_line
    REGEX "^#define[ \t]+mjVERSION_HEADER[ \t]+[0-9]+")
  string(REGEX REPLACE ".*mjVERSION_HEADER[ \t]+([0-9]+).*" "\\1" mujoco_version_number
    "${mujoco_version_line}")
  if(mujoco_version_number MATCHES "^([0-9])([0-9])([0-9]+)$")
    set(MuJoCo_VERSION "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")
  endif()
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(MuJoCo REQUIRED_VARS MuJoCo_LIBRARY MuJoCo_INCLUDE_DIR
  VERSION_VAR MuJoCo_VERSION)

if(MuJoCo_FOUND AND NOT TARGET MuJoCo::MuJoCo)
  add_library(MuJoCo::MuJoCo UNKNOWN IMPORTED)
  # Someone else's headers: system headers, so their warnings never show in our builds.
  set_target_properties(MuJoCo::MuJoCo PROPERTIES IMPORTED_LOCATION ${MuJoCo_LIBRARY}
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${MuJoCo_INCLUDE_DIR}
    INTERFACE_INCLUDE_DIRECTORIES ${MuJoCo_INCLUDE_DIR})
endif()
mark_as_advanced(MuJoCo_INCLUDE_DIR MuJoCo_LIBRARY)
