# The libFuzzer target over the scene reader (scripts/fuzz.sh configures this folder alone
# with clang).
cmake_minimum_required(VERSION 3.24)
project(crownsph_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(toml11 REQUIRED)
add_executable(crownsph_scene_fuzz scene_fuzz.cpp ../src/scene/scene.cpp ../src/scene/toml_reader.cpp)
target_include_directories(crownsph_scene_fuzz PRIVATE ../include)
target_link_libraries(crownsph_scene_fuzz PRIVATE toml11::toml11)
target_compile_options(crownsph_scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(crownsph_scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
