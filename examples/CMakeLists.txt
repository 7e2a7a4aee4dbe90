# SPDX-License-Identifier: MIT
# Examples built with the main build (VORTON_BUILD_EXAMPLES, on when Vorton is the top-level project).
# The two consumer projects (find_package_consumer/, add_subdirectory_consumer/) are separate CMake
# projects: tools/ci-integration.sh builds them against the installed package and the source tree.
add_executable(hello_world hello_world.cpp)
target_link_libraries(hello_world PRIVATE vorton::vorton $<BUILD_INTERFACE:vorton_options>)
if(VORTON_BUILD_TESTS)
    # Smoke test: the game loop runs, the body is driven, every step succeeds (exit code 0).
    add_test(NAME example.hello_world COMMAND hello_world --frames 40)
    set_tests_properties(example.hello_world PROPERTIES LABELS example TIMEOUT 120)
endif()
