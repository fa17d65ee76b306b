# Another robot project using the installed task DBN: `cmake -S . -B build -DCMAKE_PREFIX_PATH=P` where P is
# the prefix taskrec was installed to (`cmake --install build --prefix P`, or /usr for the Debian package).
cmake_minimum_required(VERSION 3.25)
project(dbn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(taskrec 0.1 REQUIRED)
add_executable(dbn_consumer main.cpp)
target_link_libraries(dbn_consumer PRIVATE taskrec::dbn taskrec::model_io)
