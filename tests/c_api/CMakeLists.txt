# SPDX-License-Identifier: MIT
# The C API test: a pure C11 program (compiled as C, no C++ in it) against the shared library vorton_c.
if(NOT TARGET vorton_c)
    return()
endif()
add_executable(c_api_test_c_api test_c_api.c)
set_target_properties(c_api_test_c_api PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINKER_LANGUAGE C)
target_link_libraries(c_api_test_c_api PRIVATE vorton_c vorton_options)
if(VORTON_SANITIZE)
    # The sanitized C++ inside vorton_c needs the C++ part of the UBSan runtime, which clang links only
    # into programs linked as C++ (the program itself stays C11).
    set_target_properties(c_api_test_c_api PROPERTIES LINKER_LANGUAGE CXX)
endif()
target_compile_definitions(c_api_test_c_api PRIVATE
    VORTON_TEST_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
    VORTON_DEMO_EXE="$<$<TARGET_EXISTS:vorton-demo>:$<TARGET_FILE:vorton-demo>>")
if(TARGET vorton-demo)
    add_dependencies(c_api_test_c_api vorton-demo)  # the C++ reference hash comes from vorton-demo --hash
endif()
add_test(NAME c_api.test_c_api COMMAND c_api_test_c_api)
set_tests_properties(c_api.test_c_api PROPERTIES LABELS unit TIMEOUT 300)
