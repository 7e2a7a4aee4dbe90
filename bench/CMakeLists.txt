# SPDX-License-Identifier: MIT
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vorton-bench ${BENCH_SOURCES})
target_include_directories(vorton-bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vorton-bench PRIVATE vorton vorton_io vorton_options)
target_compile_options(vorton-bench PRIVATE -ffp-contract=off)
