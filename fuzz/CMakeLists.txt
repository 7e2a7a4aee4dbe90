# SPDX-License-Identifier: MIT
# libFuzzer targets (build with clang: -DCMAKE_CXX_COMPILER=clang++ -DVORTON_FUZZ=ON).
foreach(name fuzz_scene fuzz_api)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE vorton vorton_io)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
