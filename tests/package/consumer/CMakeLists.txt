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
