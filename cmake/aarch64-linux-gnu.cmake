# Cross-building taskrec for 64-bit ARM boards with Debian's crossbuild-essential-arm64 and the arm64
# libraries through multiarch (`tools/setup.sh --cross arm64` installs both):
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# Debian's OpenCV cannot be installed for arm64 beside the amd64 one, so this build has TASKREC_WITH_OPENCV
# off: the runtime with the simulator, replay, the DBN, objects and actions, without the live view, the
# plots and the image tools. The tests run under qemu-aarch64-static (qemu-user-static) through
# CMAKE_CROSSCOMPILING_EMULATOR, so `ctest` works in the cross build folder as in a native one.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# Headers and libraries of the target come from the multiarch folders; programs (cmake's helpers,
# pkg-config) from the host.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")

# No fused multiply-add where the source has a multiply and an add: g++ contracts them by default in C++, and
# FMA is baseline on aarch64 but not on x86-64, so the baseline code of both computes the same bits.
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /usr/aarch64-linux-gnu)
set(TASKREC_WITH_OPENCV OFF CACHE BOOL "OpenCV (live view, plots, image tools)" FORCE)
