# A user's own C++ environment planned with aags: a standalone project that uses the
# installed package (cmake --install <aags build> --prefix <prefix>), then
#   cmake -S examples/custom_env -B build-custom -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-custom
#   build-custom/cliff_walk
cmake_minimum_required(VERSION 3.25)
project(aags_custom_env LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(aags REQUIRED)

add_executable(cliff_walk main.cpp)
target_link_libraries(cliff_walk PRIVATE aags::aags)
