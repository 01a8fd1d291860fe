# Helpers for the project's own tests, benchmarks and examples. Not installed, not exported:
# warnings and sanitizers apply to our targets only and never leak to users.

add_library(deltaarray_dev_flags INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(deltaarray_dev_flags INTERFACE
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
  if(DELTAARRAY_SANITIZE)
    target_compile_options(deltaarray_dev_flags INTERFACE
      -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(deltaarray_dev_flags INTERFACE -fsanitize=address,undefined)
  endif()
endif()

# deltaarray_program(<name> SOURCES <src>... [SIMBODY] [LIBS <lib>...])
function(deltaarray_program name)
  cmake_parse_arguments(ARG "SIMBODY" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # Simbody 3.7's own headers do not compile as C++20 (its Vec/Mat comparison operators become
  # ambiguous with the rewritten candidates of C++20's operator==), so programs that include
  # them stay C++17 whatever DELTAARRAY_CXX_STANDARD says.
  set(standard ${DELTAARRAY_CXX_STANDARD})
  if(ARG_SIMBODY)
    set(standard 17)
  endif()
  set_target_properties(${name} PROPERTIES CXX_STANDARD ${standard}
    CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_link_libraries(${name} PRIVATE deltaarray::deltaarray deltaarray_dev_flags ${ARG_LIBS})
  if(ARG_SIMBODY)
    target_link_libraries(${name} PRIVATE deltaarray::simbody)
  endif()
endfunction()
