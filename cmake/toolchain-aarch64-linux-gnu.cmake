# SPDX-License-Identifier: MIT
# Cross build for ARM64 Linux with Debian's g++-aarch64-linux-gnu and multiarch :arm64 libraries (oneTBB,
# GoogleTest); Eigen and nlohmann-json are architecture-independent headers. Executables and ctest run
# under qemu-user (tools/ci-cross.sh):
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
