find_package(GTest REQUIRED)

add_executable(crownsph_tests
  test_kernel.cpp
  test_scene.cpp
  test_layout.cpp
  test_neighbours.cpp
  test_hdf5.cpp
  test_rhs.cpp
  test_mls.cpp
  test_cli.cpp
  test_erk_tables.cpp
  test_spectrum.cpp
  test_integrators.cpp
  test_robustness.cpp
  test_fuzz_regressions.cpp
  test_crown.cpp
  test_validation.cpp
  test_threads.cpp
  test_faults.cpp
  test_ghosts.cpp
)
target_link_libraries(crownsph_tests PRIVATE crownsph_lib GTest::gtest_main)
target_compile_definitions(crownsph_tests PRIVATE
  CROWNSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CROWNSPH_BINARY="$<TARGET_FILE:crownsph>")
add_dependencies(crownsph_tests crownsph)

include(GoogleTest)
gtest_discover_tests(crownsph_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600)
