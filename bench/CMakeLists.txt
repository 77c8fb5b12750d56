find_package(benchmark REQUIRED)
add_executable(crownsph_bench rhs_bench.cpp)
target_link_libraries(crownsph_bench PRIVATE crownsph_lib benchmark::benchmark)
target_compile_definitions(crownsph_bench PRIVATE CROWNSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
