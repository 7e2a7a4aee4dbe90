# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(vorton VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
    set(VORTON_TOP_LEVEL ON)
else()
    set(VORTON_TOP_LEVEL OFF)
endif()

option(VORTON_BUILD_TESTS "Build the tests" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_GOLDEN "Build vorton-golden, the golden-hash check (tests/determinism/golden)" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_BENCH "Build the benchmark" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_DEMO "Build the demo (needs OSMesa and libpng)" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_EXAMPLES "Build examples/ (hello_world)" ${VORTON_TOP_LEVEL})
option(VORTON_BUILD_C_API "Build the C API, shared library vorton_c (needs nlohmann-json for scene files)" ${VORTON_TOP_LEVEL})
option(VORTON_INSTALL "Generate the install rules and the CMake package (find_package(vorton))" ${VORTON_TOP_LEVEL})
option(VORTON_WERROR "Treat warnings as errors (CI)" OFF)
option(VORTON_SANITIZE "Build with ASan + UBSan" OFF)
option(VORTON_FUZZ "Build the libFuzzer targets (clang)" OFF)

if(VORTON_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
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
list(FILTER VORTON_SOURCES EXCLUDE REGEX "/src/capi/")  # the C API is its own target (vorton_c, below)
add_library(vorton STATIC ${VORTON_SOURCES})
add_library(vorton::vorton ALIAS vorton)
target_compile_features(vorton PUBLIC cxx_std_17)
target_include_directories(vorton
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vorton PUBLIC TBB::tbb PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:vorton_options>)
# Determinism: no FMA contraction (bits must not depend on the ISA), errno-free math so sqrt vectorises.
target_compile_options(vorton PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
target_compile_definitions(vorton PRIVATE EIGEN_MPL2_ONLY)
set_target_properties(vorton PROPERTIES POSITION_INDEPENDENT_CODE ON)
# vorton::GetBuildInfo (vorton/version.h): only this file sees the version and build type.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
    "VORTON_VERSION_STRING=\"${PROJECT_VERSION}\";VORTON_BUILD_TYPE=\"$<IF:$<CONFIG:>,unknown,$<CONFIG>>\"")

# Scene files (JSON) and the shared scene library used by demo, tests and bench.
if(VORTON_BUILD_TESTS OR VORTON_BUILD_GOLDEN OR VORTON_BUILD_BENCH OR VORTON_BUILD_DEMO OR VORTON_BUILD_C_API)
    find_package(nlohmann_json 3.9 REQUIRED)
    add_library(vorton_io STATIC io/scene.cpp io/scene_build.cpp)
    add_library(vorton::io ALIAS vorton_io)
    target_include_directories(vorton_io PUBLIC ${PROJECT_SOURCE_DIR}/io)
    target_link_libraries(vorton_io PUBLIC vorton PRIVATE nlohmann_json::nlohmann_json vorton_options)
    target_compile_options(vorton_io PRIVATE -ffp-contract=off)
    target_compile_definitions(vorton_io PUBLIC VORTON_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes")
    set_target_properties(vorton_io PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into vorton_c.so
endif()

# The C API (include/vorton/vorton_c.h): a shared library for engines that bind from C (Unity P/Invoke,
# Godot GDExtension). It exports only the vorton_* C functions; the static vorton and vorton_io inside it
# stay hidden (--exclude-libs), so it can sit next to another copy of TBB-using C++ code.
if(VORTON_BUILD_C_API)
    add_library(vorton_c SHARED src/capi/vorton_c.cpp src/capi/vorton_c_bodies.cpp)
    add_library(vorton::vorton_c ALIAS vorton_c)
    target_include_directories(vorton_c PUBLIC
        $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
    target_link_libraries(vorton_c PRIVATE vorton vorton_io $<BUILD_INTERFACE:vorton_options>)
    target_compile_definitions(vorton_c PRIVATE VORTON_C_BUILD VORTON_VERSION_STRING="${PROJECT_VERSION}")
    target_link_options(vorton_c PRIVATE -Wl,--exclude-libs,ALL)
    # clang links the sanitizer runtime into executables only: a sanitized .so leaves its hooks to the
    # program that loads it, so "no undefined symbols" holds only for normal builds.
    if(NOT VORTON_SANITIZE)
        target_link_options(vorton_c PRIVATE -Wl,--no-undefined)
    endif()
    set_target_properties(vorton_c PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

# Install rules and the CMake package: find_package(vorton) gives vorton::vorton (and vorton::vorton_c).
if(VORTON_INSTALL)
    include(GNUInstallDirs)
    include(CMakePackageConfigHelpers)
    set(VORTON_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vorton)
    set(VORTON_INSTALL_TARGETS vorton)
    if(TARGET vorton_c)
        list(APPEND VORTON_INSTALL_TARGETS vorton_c)
    endif()
    install(TARGETS ${VORTON_INSTALL_TARGETS} EXPORT vortonTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/vorton DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
    install(EXPORT vortonTargets NAMESPACE vorton:: DESTINATION ${VORTON_CMAKE_DIR})
    configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vortonConfig.cmake.in
        ${PROJECT_BINARY_DIR}/vortonConfig.cmake INSTALL_DESTINATION ${VORTON_CMAKE_DIR})
    write_basic_package_version_file(${PROJECT_BINARY_DIR}/vortonConfigVersion.cmake
        VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
    install(FILES ${PROJECT_BINARY_DIR}/vortonConfig.cmake ${PROJECT_BINARY_DIR}/vortonConfigVersion.cmake
        DESTINATION ${VORTON_CMAKE_DIR})
endif()

if(VORTON_BUILD_DEMO)
    add_subdirectory(demo)
endif()
if(VORTON_FUZZ)
    add_subdirectory(fuzz)
endif()
if(VORTON_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(VORTON_BUILD_TESTS OR VORTON_BUILD_GOLDEN)
    enable_testing()
endif()
if(VORTON_BUILD_TESTS)
    add_subdirectory(tests)
endif()
if(VORTON_BUILD_GOLDEN)
    add_subdirectory(tests/determinism/golden)
endif()
if(VORTON_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
