# SPDX-License-Identifier: MIT
# A game project that builds Vorton from source as part of its own build, two ways:
#  * add_subdirectory (default): Vorton's source tree is vendored or a git submodule;
#      cmake -S examples/add_subdirectory_consumer -B build-sub -DVORTON_SOURCE_DIR=/path/to/vorton
#  * FetchContent (-DCONSUMER_USE_FETCHCONTENT=ON): CMake downloads and unpacks it. A real project names
#    a release archive or a git tag; VORTON_FETCH_URL takes any URL, including a local archive
#    (file:///tmp/vorton-src.tar.gz, e.g. from `git archive`), so this works offline.
# As a subproject Vorton turns its tests, benchmark, demo, examples, C API and install rules off by itself
# (each option defaults to "top level"); they are set here explicitly to show the switches.
cmake_minimum_required(VERSION 3.25)
project(vorton_add_subdirectory_consumer LANGUAGES CXX)

option(CONSUMER_USE_FETCHCONTENT "Get Vorton with FetchContent instead of add_subdirectory" OFF)
set(VORTON_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." CACHE PATH "Vorton source tree (add_subdirectory)")
set(VORTON_FETCH_URL "" CACHE STRING "Archive URL of the Vorton sources (FetchContent)")

set(VORTON_BUILD_TESTS OFF)
set(VORTON_BUILD_BENCH OFF)
set(VORTON_BUILD_DEMO OFF)
set(VORTON_BUILD_EXAMPLES OFF)

if(CONSUMER_USE_FETCHCONTENT)
    if(VORTON_FETCH_URL STREQUAL "")
        message(FATAL_ERROR "CONSUMER_USE_FETCHCONTENT needs VORTON_FETCH_URL (a release archive, or file:///... )")
    endif()
    include(FetchContent)
    FetchContent_Declare(vorton URL ${VORTON_FETCH_URL} DOWNLOAD_EXTRACT_TIMESTAMP ON)
    FetchContent_MakeAvailable(vorton)
    set(how "FetchContent")
else()
    add_subdirectory(${VORTON_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vorton)
    set(how "add_subdirectory")
endif()

foreach(t vorton-demo vorton-bench hello_world vorton_c)
    if(TARGET ${t})
        message(FATAL_ERROR "${t} was built although it is switched off for subprojects")
    endif()
endforeach()

add_executable(game main.cpp)
target_link_libraries(game PRIVATE vorton::vorton)
target_compile_definitions(game PRIVATE CONSUMER_HOW="${how}")
