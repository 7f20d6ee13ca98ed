find_package(benchmark CONFIG REQUIRED)
# Google Benchmark programs: bench_*.cpp.
file(GLOB GLINT_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
add_executable(glint_bench ${GLINT_BENCH_SOURCES})
target_link_libraries(glint_bench PRIVATE Glint::core benchmark::benchmark PkgConfig::EPOXY assimp::assimp nlohmann_json::nlohmann_json)
target_compile_definitions(glint_bench PRIVATE GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}")
add_dependencies(glint_bench glint_resources)
glint_set_warnings(glint_bench)

# The encoding floor that scripts/bench-sequence.sh compares against: Glint's libpng
# encoder alone for PNG (core/src/io/png_codec.cpp), OpenImageIO for the rest.
add_executable(glint_encode_floor encode_floor.cpp)
target_include_directories(glint_encode_floor PRIVATE "${PROJECT_SOURCE_DIR}/core/src")
target_link_libraries(glint_encode_floor PRIVATE Glint::core PNG::PNG OpenImageIO::OpenImageIO Threads::Threads)
glint_set_warnings(glint_encode_floor)
