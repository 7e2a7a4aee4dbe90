# SPDX-License-Identifier: MIT
# The golden-hash check (label determinism): vorton-golden runs every case of golden_hashes.txt and
# compares the final state hashes. It needs only the library and vorton_io, so cross builds (ARM64 under
# qemu, tools/ci-cross.sh) and the clang build build just this target. Regenerate the table with
# tools/update-golden-hashes.sh.
add_executable(vorton-golden golden_hashes.cpp)
target_link_libraries(vorton-golden PRIVATE vorton vorton_io vorton_options)
target_compile_options(vorton-golden PRIVATE -ffp-contract=off)
target_compile_definitions(vorton-golden PRIVATE VORTON_GOLDEN_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/golden_hashes.txt")

# Native builds check 1 and 2 threads. Under an emulator (CMAKE_CROSSCOMPILING_EMULATOR, e.g.
# qemu-aarch64) one thread only: oneTBB's workers hang under qemu-user.
set(golden_threads 1 2)
if(CMAKE_CROSSCOMPILING)
    set(golden_threads 1)
endif()
foreach(t ${golden_threads})
    add_test(NAME determinism_golden_hashes_${t}_threads COMMAND vorton-golden --threads ${t})
    set_tests_properties(determinism_golden_hashes_${t}_threads PROPERTIES LABELS determinism TIMEOUT 900)
endforeach()
