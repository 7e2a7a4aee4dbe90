# SPDX-License-Identifier: MIT
# vorton-demo: the headless demo. Rendering (OSMesa + libpng) lives in render/ (vorton_render).
add_subdirectory(render)
add_executable(vorton-demo main.cpp cli.cpp run.cpp stats.cpp progress.cpp frames.cpp compare.cpp)
target_link_libraries(vorton-demo PRIVATE vorton vorton_io vorton_render vorton_options)
target_compile_options(vorton-demo PRIVATE -ffp-contract=off)
