# An outside project that embeds one reeb module, found through an install
# prefix:  cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.16)
project(reeb_consumer LANGUAGES CXX)
find_package(reeb REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE reeb::mesh)
