# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(vorton VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
    set(VORTON_TOP_LEVEL ON)
else()
    set(VORTON_TOP_LEVEL OFF)
endif()

option(VORTON_BUILD_TESTS "Build the tests" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_BENCH "Build the benchmark" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_DEMO "Build the demo (needs OSMesa and libpng)" ${VORTON_TOP_LEVEL})
option(VORTON_WERROR "Treat warnings as errors (CI)" OFF)
option(VORTON_SANITIZE "Build with ASan + UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(TBB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings and determinism flags, private to our own targets.
add_library(vorton_options INTERFACE)
target_compile_options(vorton_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic -Wshadow>
    $<$<BOOL:${VORTON_WERROR}>:-Werror>)
if(VORTON_SANITIZE)
    target_compile_options(vorton_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(vorton_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# The library: TBB and Eigen only.
file(GLOB_RECURSE VORTON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(vorton STATIC ${VORTON_SOURCES})
add_library(vorton::vorton ALIAS vorton)
target_compile_features(vorton PUBLIC cxx_std_17)
target_include_directories(vorton
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vorton PUBLIC TBB::tbb PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:vorton_options>)
# Determinism: no FMA contraction (bits must not depend on the ISA), errno-free math so sqrt vectorises.
target_compile_options(vorton PRIVATE -ffp-contract=off -fno-math-errno)
target_compile_definitions(vorton PRIVATE EIGEN_MPL2_ONLY)
set_target_properties(vorton PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Scene files (JSON) and the shared scene library used by demo, tests and bench.
if(VORTON_BUILD_TESTS OR VORTON_BUILD_BENCH OR VORTON_BUILD_DEMO)
    find_package(nlohmann_json 3.9 REQUIRED)
    add_library(vorton_io STATIC io/scene.cpp)
    add_library(vorton::io ALIAS vorton_io)
    target_include_directories(vorton_io PUBLIC ${PROJECT_SOURCE_DIR}/io)
    target_link_libraries(vorton_io PUBLIC vorton PRIVATE nlohmann_json::nlohmann_json vorton_options)
    target_compile_options(vorton_io PRIVATE -ffp-contract=off)
    target_compile_definitions(vorton_io PUBLIC VORTON_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes")
endif()

if(VORTON_BUILD_DEMO)
    add_subdirectory(demo)
endif()
if(VORTON_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(VORTON_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
