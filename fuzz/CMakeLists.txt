# The libFuzzer target over the scene reader (scripts/fuzz.sh configures this folder alone
# with clang). The terms read their own keys (include/crownsph/terms/term.hpp), so they come along,
# with what they call: the ghosts, Eigen and OpenMP; and the wall models, whose names the scene
# checks physics.wall_model against.
cmake_minimum_required(VERSION 3.24)
project(crownsph_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(toml11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
file(GLOB TERM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/../src/terms/*.cpp
     ${CMAKE_SOURCE_DIR}/../src/terms/surface/*.cpp)
add_executable(crownsph_scene_fuzz scene_fuzz.cpp ../src/scene/scene.cpp ../src/scene/toml_reader.cpp
  ../src/ghosts/ghosts.cpp ../src/parallel/communicator.cpp ../src/walls/repulsion.cpp
  ../src/walls/models.cpp ${TERM_SOURCES})
target_include_directories(crownsph_scene_fuzz PRIVATE ../include)
target_link_libraries(crownsph_scene_fuzz PRIVATE toml11::toml11 Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(crownsph_scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(crownsph_scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
