# SPDX-License-Identifier: MIT
# vorton_bench_measure: the long-run (soak) and trajectory measures of issue 14, shared by vorton-bench and
# the ctest label `soak`. It compiles the demo's option code (demo/cli.cpp, setting_flags.cpp,
# cli_values.cpp) so scenes are prepared exactly as vorton-demo prepares them (demo::ApplyOptions) and
# sweep settings parse as its setting flags (demo::SettingFlags).
add_library(vorton_bench_measure STATIC soak_checks.cpp trajectory_measure.cpp ${PROJECT_SOURCE_DIR}/demo/cli.cpp
    ${PROJECT_SOURCE_DIR}/demo/setting_flags.cpp ${PROJECT_SOURCE_DIR}/demo/cli_values.cpp)
target_include_directories(vorton_bench_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/demo)
target_link_libraries(vorton_bench_measure PUBLIC vorton vorton_io PRIVATE vorton_options)
target_compile_options(vorton_bench_measure PRIVATE -ffp-contract=off)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(vorton-bench ${BENCH_SOURCES})
target_include_directories(vorton-bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vorton-bench PRIVATE vorton_bench_measure vorton vorton_io vorton_options)
target_compile_options(vorton-bench PRIVATE -ffp-contract=off)
