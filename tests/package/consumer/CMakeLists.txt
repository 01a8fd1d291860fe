cmake_minimum_required(VERSION 3.21)
project(deltaarray_consumer LANGUAGES CXX)

if(CONSUMER_MODE STREQUAL "add_subdirectory")
  add_subdirectory(${DELTAARRAY_SOURCE_DIR} deltaarray)
  # Not top level: the library must not build its tests, benchmarks or examples here.
  if(TARGET deltaarray_dev_flags)
    message(FATAL_ERROR "deltaarray built its own programs inside a consumer project")
  endif()
else()
  find_package(deltaarray 0.1 CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE deltaarray::deltaarray)
if(CONSUMER_MODE STREQUAL "add_subdirectory")
  target_compile_definitions(consumer PRIVATE CONSUMER_HEADERS_IT_USES=1)
endif()
# The compiled mode, when the package has its library (built with DELTAARRAY_COMPILED_LIB=ON):
# the consumer links it, so the installed library is used as a user would.
if(TARGET deltaarray::compiled)
  target_link_libraries(consumer PRIVATE deltaarray::compiled)
  message(STATUS "consumer: deltaarray::compiled found, built in the compiled mode")
endif()

# deltaarray::mpi, when the package has it: a program on it must build (and link MPI).
if(TARGET deltaarray::mpi)
  add_executable(consumer_mpi main_mpi.cpp)
  target_link_libraries(consumer_mpi PRIVATE deltaarray::mpi)
  message(STATUS "consumer: deltaarray::mpi found")
elseif(deltaarray_HAS_MPI)
  message(FATAL_ERROR "deltaarray says it was built with MPI, but deltaarray::mpi is missing")
endif()

# deltaarray::simbody, when the package has it: a program on its part-to-part contact must
# build and link libccd (found again by the package config through pkg-config).
if(TARGET deltaarray::simbody)
  add_executable(consumer_part_contact main_part_contact.cpp)
  target_link_libraries(consumer_part_contact PRIVATE deltaarray::simbody)
  message(STATUS "consumer: deltaarray::simbody found")
elseif(deltaarray_HAS_SIMBODY)
  message(FATAL_ERROR "deltaarray says it was built with Simbody, but deltaarray::simbody is missing")
endif()
