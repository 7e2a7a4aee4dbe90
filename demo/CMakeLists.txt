# SPDX-License-Identifier: MIT
add_executable(vorton-demo main.cpp cli.cpp run.cpp stats.cpp progress.cpp)
target_link_libraries(vorton-demo PRIVATE vorton vorton_io vorton_options)
target_compile_options(vorton-demo PRIVATE -ffp-contract=off)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
    add_subdirectory(render)
endif()
