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
  test_measures.cpp
  test_validation.cpp
  test_threads.cpp
  test_faults.cpp
  test_ghosts.cpp
  test_axisymmetric.cpp
)
target_link_libraries(crownsph_tests PRIVATE crownsph_lib GTest::gtest_main)
target_compile_definitions(crownsph_tests PRIVATE
  CROWNSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CROWNSPH_BINARY="$<TARGET_FILE:crownsph>")
add_dependencies(crownsph_tests crownsph)

include(GoogleTest)
gtest_discover_tests(crownsph_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600)

# A run split over processes against the same run on one (CROWNSPH_MPI=ON): the test program
# under mpirun with 2 and 3 processes (3 on this 2-core machine: --oversubscribe), one OpenMP
# thread each; and the command line's `mpirun -np 2 crownsph run` against `crownsph run`.
if(CROWNSPH_MPI)
  add_executable(crownsph_mpi_tests test_mpi.cpp)
  target_link_libraries(crownsph_mpi_tests PRIVATE crownsph_lib GTest::gtest)
  target_compile_definitions(crownsph_mpi_tests PRIVATE CROWNSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Open MPI refuses root without these (CI runs as root in a container).
  set(CROWNSPH_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1)
  foreach(np 2 3)
    add_test(NAME Mpi.np${np}
      COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np}
              $<TARGET_FILE:crownsph_mpi_tests>)
    set_tests_properties(Mpi.np${np} PROPERTIES ENVIRONMENT "${CROWNSPH_MPI_ENV}" TIMEOUT 600
      PROCESSORS ${np})
  endforeach()
  add_test(NAME Mpi.CommandLineGivesTheOneProcessAnswer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_cli.sh $<TARGET_FILE:crownsph> ${MPIEXEC_EXECUTABLE}
            ${CMAKE_SOURCE_DIR}/cases/paper_case2_coarse.toml)
  set_tests_properties(Mpi.CommandLineGivesTheOneProcessAnswer PROPERTIES
    ENVIRONMENT "${CROWNSPH_MPI_ENV}" TIMEOUT 600 PROCESSORS 2)
  # The axisymmetric geometry's planar masses and hoop terms across the slabs' halo.
  add_test(NAME Mpi.AxisymmetricGivesTheOneProcessAnswer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_cli.sh $<TARGET_FILE:crownsph> ${MPIEXEC_EXECUTABLE}
            ${CMAKE_SOURCE_DIR}/cases/hydrostatic_cylinder.toml)
  set_tests_properties(Mpi.AxisymmetricGivesTheOneProcessAnswer PROPERTIES
    ENVIRONMENT "${CROWNSPH_MPI_ENV}" TIMEOUT 600 PROCESSORS 2)
endif()
