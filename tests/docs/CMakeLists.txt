# The docs' result tables against the committed result files they come from (docs_tables.cpp
# says how a block is marked). Not a GoogleTest program: a tool that scripts/main_job_table.sh
# also runs with --write.
deltaarray_program(docs_tables SOURCES docs_tables.cpp)
add_test(NAME docs.tables COMMAND docs_tables ${PROJECT_SOURCE_DIR}/docs)
# The check itself: a fixture whose blocks match passes, one whose block is stale fails and
# says which block (the exit code alone would not tell a stale block from a missing file).
add_test(NAME docs.tables_fixture_fresh
  COMMAND docs_tables ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/fresh)
add_test(NAME docs.tables_fixture_stale
  COMMAND docs_tables ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stale)
set_tests_properties(docs.tables_fixture_stale PROPERTIES
  PASS_REGULAR_EXPRESSION "stale.md: the block 'file table.md' differs.*1 differ from their result files")
set_tests_properties(docs.tables docs.tables_fixture_fresh docs.tables_fixture_stale
  PROPERTIES LABELS docs)

# The benchmark shapes' figure (geometry/benchmark_shapes.hpp) drawn again and compared with
# the committed one, so that a change to a shape comes with its figure
# (`benchmark_shapes_figure docs/figures/shapes/benchmark_shapes.svg` rewrites it).
deltaarray_program(benchmark_shapes_figure SOURCES benchmark_shapes_figure.cpp)
add_test(NAME docs.benchmark_shapes_figure COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:benchmark_shapes_figure>
  -DOUT=${CMAKE_CURRENT_BINARY_DIR}/benchmark_shapes.svg
  -DCOMMITTED=${PROJECT_SOURCE_DIR}/docs/figures/shapes/benchmark_shapes.svg
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_same_figure.cmake)
set_tests_properties(docs.benchmark_shapes_figure PROPERTIES LABELS docs)
