# SPDX-License-Identifier: MIT
# A project that uses an installed Vorton through its CMake package:
#   cmake --install <vorton build> --prefix /opt/vorton
#   cmake -S examples/find_package_consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/vorton
#   cmake --build build-consumer && build-consumer/consumer && build-consumer/consumer_c
cmake_minimum_required(VERSION 3.16)
project(vorton_find_package_consumer LANGUAGES C CXX)

# The package finds its own dependencies (TBB, Eigen). OPTIONAL_COMPONENTS: the C API is there when the
# package was built with VORTON_BUILD_C_API (the default for a top-level build).
find_package(vorton 0.1 REQUIRED OPTIONAL_COMPONENTS c_api)
message(STATUS "vorton ${vorton_VERSION} from ${vorton_DIR} (C API: ${vorton_c_api_FOUND})")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vorton::vorton)

if(vorton_c_api_FOUND)
    add_executable(consumer_c main_c.c)
    set_target_properties(consumer_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
    target_link_libraries(consumer_c PRIVATE vorton::vorton_c)
endif()
