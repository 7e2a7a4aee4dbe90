# SPDX-License-Identifier: MIT
# vorton-demo: the headless demo. Rendering (OSMesa + libpng) lives in render/ (vorton_render).
add_subdirectory(render)
add_executable(vorton-demo main.cpp cli.cpp cli_values.cpp setting_flags.cpp run.cpp stats.cpp progress.cpp frames.cpp
    compare.cpp video.cpp)
target_link_libraries(vorton-demo PRIVATE vorton vorton_io vorton_render vorton_options)
target_compile_options(vorton-demo PRIVATE -ffp-contract=off)
# The demo prints the tools/plot_stats.py command after a --stats run.
target_compile_definitions(vorton-demo PRIVATE VORTON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
