# A controller plugin built out of formsim's tree, against an installed formsim:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<formsim prefix>
#   cmake --build build-example
#   formsim run worlds/follow-n2.yaml --out out --controller 2=plugin:build-example/libcentre_follower.so
cmake_minimum_required(VERSION 3.22)
project(formsim_example_cpp LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(formsim 0.1 REQUIRED)

# MODULE: a library to dlopen, not to link against. Only the C ABI's functions are exported.
add_library(centre_follower MODULE centre_follower.cc)
target_link_libraries(centre_follower PRIVATE formsim::plugin)
set_target_properties(centre_follower PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
