# Packaging: a downstream project uses deltaarray through find_package after cmake --install,
# and through add_subdirectory. Both configure, build and run the consumer.
set(prefix ${CMAKE_BINARY_DIR}/package-test/prefix)
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${prefix})
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP deltaarray_installed LABELS package)

set(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
add_test(NAME package.find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${consumer}
    ${CMAKE_BINARY_DIR}/package-test/find_package
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
      -DCONSUMER_MODE=find_package
    --test-command consumer)
set_tests_properties(package.find_package PROPERTIES FIXTURES_REQUIRED deltaarray_installed
  LABELS package TIMEOUT 600)

add_test(NAME package.add_subdirectory
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${consumer}
    ${CMAKE_BINARY_DIR}/package-test/add_subdirectory
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DDELTAARRAY_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release
      -DCONSUMER_MODE=add_subdirectory
    --test-command consumer)
set_tests_properties(package.add_subdirectory PROPERTIES LABELS package TIMEOUT 600)
