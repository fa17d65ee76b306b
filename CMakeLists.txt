cmake_minimum_required(VERSION 3.25)

# An in-source build (`cmake .`) litters the sources with CMakeFiles/ and a CMakeCache.txt: refused.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "taskrec: build out of the source tree, e.g. `cmake -S . -B build`; remove the "
                      "CMakeCache.txt and CMakeFiles/ this run left in ${CMAKE_SOURCE_DIR}")
endif()

project(taskrec VERSION 0.1.0 LANGUAGES CXX)

# taskrec: task recognition and prediction for a robot watching a kitchen.
# `cmake -S . -B build && cmake --build build` needs no other flags; every executable lands in build/bin/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TASKREC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TASKREC_WERROR "Treat warnings as errors" OFF)
# OpenCV draws the live view and the plots, reads images and trains the object SVM. Without it (the aarch64
# build, where Debian's OpenCV cannot be installed beside the host's) the core still builds and is tested:
# the runtime with the simulator, replay, the DBN, objects and actions, and their tests.
option(TASKREC_WITH_OPENCV "Build the parts that need OpenCV (live view, plots, image tools)" ON)
option(TASKREC_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang, e.g. clang++-14; adds ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(TASKREC_WERROR)
  add_compile_options(-Werror)
endif()

if(TASKREC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TASKREC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TASKREC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library with libFuzzer's coverage and the sanitizers; the targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(TASKREC_WITH_OPENCV)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs highgui ml)
endif()
find_package(doctest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)

# The project's source root is the include root: #include "algo/dbn/filter.hpp".
set(TASKREC_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(algo)
add_subdirectory(hal)
add_subdirectory(firmware_like)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)

# Install rules, the CMake package and the Debian package (docs/deploy.md).
include(cmake/install.cmake)
include(cmake/package.cmake)
if(TASKREC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
