# SPDX-License-Identifier: MIT
# vorton_render: offscreen (OSMesa) fixed-function renderer + PNG utilities for the demo.
# Included from demo/CMakeLists.txt via add_subdirectory(render). Independent of the simulation
# library: it only takes plain float arrays. (No cmake_minimum_required here: it would reset the
# parent's policy settings for this directory.)

# --- OSMesa -------------------------------------------------------------------------------------------
# Prefer pkg-config (gives the right flags on distros that move headers); fall back to a plain search.
# libOSMesa exports the GL entry points itself, so we deliberately do NOT link libGL (glvnd's libGL
# would route gl* calls through GLX, which has no current context when rendering with OSMesa).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(VORTON_OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(TARGET PkgConfig::VORTON_OSMESA)
    set(VORTON_OSMESA_TARGET PkgConfig::VORTON_OSMESA)
else()
    find_library(VORTON_OSMESA_LIBRARY NAMES OSMesa OSMesa32 OSMesa16)
    find_path(VORTON_OSMESA_INCLUDE_DIR NAMES GL/osmesa.h)
    if(NOT VORTON_OSMESA_LIBRARY OR NOT VORTON_OSMESA_INCLUDE_DIR)
        message(FATAL_ERROR "vorton_render: OSMesa not found (Debian/Ubuntu: apt install libosmesa6-dev)")
    endif()
    add_library(vorton_osmesa INTERFACE)
    target_link_libraries(vorton_osmesa INTERFACE ${VORTON_OSMESA_LIBRARY})
    target_include_directories(vorton_osmesa INTERFACE ${VORTON_OSMESA_INCLUDE_DIR})
    set(VORTON_OSMESA_TARGET vorton_osmesa)
endif()

# --- libpng -------------------------------------------------------------------------------------------
find_package(PNG REQUIRED)

add_library(vorton_render STATIC
    camera.cpp
    font5x7.cpp
    gl_context.cpp
    image.cpp
    path_lines.cpp
    renderer.cpp
    renderer_scenery.cpp
)

# Consumers include "render/renderer.h", "render/image.h", ... (parent directory on the path), which
# keeps generic names like image.h from shadowing other folders' headers.
target_include_directories(vorton_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(vorton_render PUBLIC cxx_std_17)
set_target_properties(vorton_render PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # No fused multiply-add contraction: keeps the CPU-side maths (camera, colours) bit-reproducible
    # across optimisation levels, which the pixel-hash tests rely on.
    target_compile_options(vorton_render PRIVATE -ffp-contract=off -Wall -Wextra)
endif()
target_link_libraries(vorton_render PUBLIC ${VORTON_OSMESA_TARGET} PNG::PNG)
# Inside the Vorton build, also pick up the project-wide warning/-Werror/sanitizer switches
# (flags only; this is not the simulation library).
if(TARGET vorton_options)
    target_link_libraries(vorton_render PRIVATE vorton_options)
endif()
