cmake_minimum_required(VERSION 3.24)
# C is enabled as well as C++: SUNDIALS' CMake package config looks for OpenMP::OpenMP_C.
project(crownsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CROWNSPH_WERROR "Treat compiler warnings as errors" OFF)
option(CROWNSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CROWNSPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CROWNSPH_BUILD_BENCHMARKS "Build the Google Benchmark executable (bench/)" ON)
# -march=native: the instruction set of the machine that builds (AVX2 / AVX-512, FMA instead of
# SSE2): 7.5 % off the right-hand side on 2 threads (docs/performance.md). The binary then runs
# only on CPUs like the builder's, and its results differ from a portable build's
# (-DCROWNSPH_NATIVE=OFF) in the last bits (FMA contraction).
# MPI: `mpirun -np N crownsph run` splits one run over N processes (docs/running.md). Off: no
# MPI anywhere, and a run is one process as before.
option(CROWNSPH_MPI "Build with MPI (Open MPI) for runs over several processes" OFF)
option(CROWNSPH_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)

find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spectra 1.0 REQUIRED)  # Arnoldi for `crownsph spectrum` (header-only)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(toml11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C CXX)
if(CROWNSPH_MPI)
  find_package(MPI REQUIRED COMPONENTS C CXX)
endif()

add_compile_options(-Wall -Wextra)
# Nothing reads errno after a math call; without this the compiler must keep every sqrt scalar
# (to set errno on a negative argument) and cannot vectorise the kernel evaluations.
add_compile_options(-fno-math-errno)
if(CROWNSPH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CROWNSPH_HAS_MARCH_NATIVE)
  if(NOT CROWNSPH_HAS_MARCH_NATIVE)
    message(FATAL_ERROR "CROWNSPH_NATIVE: the compiler does not accept -march=native")
  endif()
  add_compile_options(-march=native)
endif()
if(CROWNSPH_WERROR)
  add_compile_options(-Werror)
endif()
if(CROWNSPH_SANITIZE)
  # No recovery: undefined behaviour aborts the test that hits it instead of only printing.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The version string and git commit go into every summary.json. The commit is read at every
# build, not at configure time, so that a binary never names a commit it was not built from
# (compare/sweep.py keys its cache on it); the header is rewritten only when it changes.
add_custom_target(crownsph_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_SOURCE_DIR}/src/version.hpp.in
          -DOUT=${CMAKE_BINARY_DIR}/generated/crownsph/version.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/crownsph/version.hpp
  COMMENT "crownsph version and commit")

# Every file in src/terms/ is a term or a pass of the model (term.hpp): a new term is its file and
# one line in src/terms/registry.def, nothing here.
file(GLOB CROWNSPH_TERM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/terms/*.cpp
     ${CMAKE_SOURCE_DIR}/src/terms/surface/*.cpp)
add_library(crownsph_lib
  ${CROWNSPH_TERM_SOURCES}
  src/model/forces.cpp
  src/model/geometry.cpp
  src/model/mls.cpp
  src/scene/toml_reader.cpp
  src/scene/scene.cpp
  src/layout/layout.cpp
  src/neighbours/neighbours.cpp
  src/walls/walls.cpp
  src/walls/models.cpp
  src/walls/repulsion.cpp
  src/ghosts/ghosts.cpp
  src/rhs/rhs.cpp
  src/rhs/semidiscretisation.cpp
  src/parallel/thread_governor.cpp
  src/parallel/communicator.cpp
  src/parallel/decomposition.cpp
  src/integrators/predictor_corrector.cpp
  src/integrators/sundials.cpp
  src/integrators/arkode_erk.cpp
  src/integrators/erk_tables.cpp
  src/integrators/cvode_adams.cpp
  src/integrators/factory.cpp
  src/io/hdf5.cpp
  src/io/file.cpp
  src/io/output.cpp
  src/analysis/diagnostics.cpp
  src/analysis/state_diff.cpp
  src/analysis/crown.cpp
  src/analysis/measures.cpp
  src/analysis/probes.cpp
  src/analysis/modes.cpp
  src/analysis/spectrum.cpp
  src/run/simulation.cpp
)
set_target_properties(crownsph_lib PROPERTIES OUTPUT_NAME crownsph)
add_dependencies(crownsph_lib crownsph_version)
# GCC 12 sees a "maybe uninitialized" AVX-512 register inside Eigen's dense eigensolver
# (avx512fintrin.h, -march=native): a false positive in a system header's code instantiated here.
set_source_files_properties(src/analysis/spectrum.cpp PROPERTIES COMPILE_OPTIONS
  -Wno-maybe-uninitialized)
target_include_directories(crownsph_lib PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(crownsph_lib PUBLIC
  SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial
  Eigen3::Eigen Spectra::Spectra hdf5::hdf5 toml11::toml11 OpenMP::OpenMP_CXX)
if(CROWNSPH_MPI)
  target_link_libraries(crownsph_lib PUBLIC MPI::MPI_CXX SUNDIALS::nvecmpiplusx)
  target_compile_definitions(crownsph_lib PUBLIC CROWNSPH_HAVE_MPI)
endif()

add_executable(crownsph src/cli/main.cpp src/cli/progress.cpp src/cli/spectrum_command.cpp)
target_link_libraries(crownsph PRIVATE crownsph_lib)

if(CROWNSPH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(CROWNSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
