# An out-of-tree project that uses the *installed* vamm package, compiled the way robot firmware
# includes the core: no exceptions, no RTTI.
cmake_minimum_required(VERSION 3.22)
project(vamm_consumer LANGUAGES CXX)

find_package(vamm CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vamm::vamm)
target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Werror)

enable_testing()
add_test(NAME consumer COMMAND consumer)
