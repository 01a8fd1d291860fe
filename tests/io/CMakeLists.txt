file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
deltaarray_test(test_io SOURCES ${sources})

# The replay page (io/replay.hpp) in a real browser: headless Chromium driven over the
# DevTools protocol, libpng to read its screenshots (browser/test_replay_browser.cpp). One
# ctest case (label browser) runs the whole program, so one browser serves every check (about
# 10 s). Release-type builds only: the sanitizer build skips it (it would test the browser's
# pipe, not our code, under ASan). Without Chromium or libpng the case is reported as skipped,
# never passed; -DDELTAARRAY_REQUIRE_BROWSER=ON (scripts/test.sh) makes that a configure error.
option(DELTAARRAY_REQUIRE_BROWSER "Fail configuring when the browser test cannot be built" OFF)
find_program(DELTAARRAY_CHROMIUM NAMES chromium chromium-browser google-chrome-stable google-chrome
  DOC "headless browser for the replay page's test")
find_package(PNG QUIET)
if(DELTAARRAY_SANITIZE)
  message(STATUS "deltaarray: the browser test runs in the Release build, not with sanitizers")
elseif(DELTAARRAY_CHROMIUM AND PNG_FOUND)
  message(STATUS "deltaarray: browser test with ${DELTAARRAY_CHROMIUM}")
  deltaarray_program(test_replay_browser SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_replay_browser.cpp
    LIBS GTest::gtest GTest::gtest_main PNG::PNG)
  target_include_directories(test_replay_browser PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
  add_test(NAME browser.replay COMMAND test_replay_browser)
  set_tests_properties(browser.replay PROPERTIES LABELS browser TIMEOUT 120
    ENVIRONMENT "DELTAARRAY_CHROMIUM=${DELTAARRAY_CHROMIUM}")
else()
  set(missing "")
  if(NOT DELTAARRAY_CHROMIUM)
    list(APPEND missing "Chromium (Debian package chromium)")
  endif()
  if(NOT PNG_FOUND)
    list(APPEND missing "libpng (Debian package libpng-dev)")
  endif()
  list(JOIN missing " and " missing)
  if(DELTAARRAY_REQUIRE_BROWSER)
    message(FATAL_ERROR "deltaarray: DELTAARRAY_REQUIRE_BROWSER is ON but ${missing} not found "
      "(scripts/install-deps.sh installs them)")
  endif()
  message(WARNING "deltaarray: ${missing} not found: the replay page's browser test is skipped "
    "(scripts/install-deps.sh installs them)")
  add_test(NAME browser.replay COMMAND sh -c "echo 'skipped: ${missing} not found at configure time'; exit 77")
  set_tests_properties(browser.replay PROPERTIES LABELS browser SKIP_RETURN_CODE 77)
endif()

# The page's script and style are real files (assets/replay/), inlined into the committed
# header io/detail/replay_page.hpp by replay_assets; the header must be what the files give.
deltaarray_program(replay_assets SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/replay_assets.cpp)
add_test(NAME io.replay_assets COMMAND replay_assets ${PROJECT_SOURCE_DIR})
set_tests_properties(io.replay_assets PROPERTIES LABELS unit)
# The scripts are checked by their own tool: Node's parser (Debian package nodejs).
find_program(DELTAARRAY_NODE NAMES node nodejs DOC "Node.js, to check the replay page's script")
if(DELTAARRAY_NODE)
  add_test(NAME io.replay_page_js COMMAND ${DELTAARRAY_NODE} --check
    ${PROJECT_SOURCE_DIR}/assets/replay/page.js)
  set_tests_properties(io.replay_page_js PROPERTIES LABELS unit)
  add_test(NAME io.replay_parts_js COMMAND ${DELTAARRAY_NODE} --check
    ${PROJECT_SOURCE_DIR}/assets/replay/parts.js)
  set_tests_properties(io.replay_parts_js PROPERTIES LABELS unit)
elseif(DELTAARRAY_REQUIRE_BROWSER)
  message(FATAL_ERROR "deltaarray: DELTAARRAY_REQUIRE_BROWSER is ON but Node.js (Debian package "
    "nodejs), which checks the replay page's script, was not found (scripts/install-deps.sh)")
endif()
