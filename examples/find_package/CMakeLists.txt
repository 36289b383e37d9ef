# A project of a user's own that uses an installed aags through find_package.
#   cmake --install build --prefix /opt/aags
#   cmake -S examples/find_package -B /tmp/consumer -DCMAKE_PREFIX_PATH=/opt/aags && cmake --build /tmp/consumer
cmake_minimum_required(VERSION 3.20)
project(aags_consumer LANGUAGES CXX)
find_package(aags 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aags::aags)
