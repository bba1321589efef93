# A project outside the dribble tree that uses the installed package, as a
# downstream user would: tests/package_consumer/run_consumer_test.cmake
# installs the build into a temporary prefix and builds this against it.
cmake_minimum_required(VERSION 3.25)
project(dribble_package_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dribble 0.1 CONFIG REQUIRED)

add_executable(package_consumer main.cpp)
# dribble::cli brings dribble::optim and dribble::model; naming all three
# checks that each exported name exists.
target_link_libraries(package_consumer PRIVATE dribble::model dribble::optim dribble::cli)
target_compile_options(package_consumer PRIVATE -Wall -Wextra -Werror)
# Passed to the program: where the package put its studies.
target_compile_definitions(package_consumer PRIVATE
  CONSUMER_STUDIES_DIR="${dribble_STUDIES_DIR}")
