# A program of your own that runs a DND controller (docs/embedding.md): the pendulum's LLJC
# (examples/pendulum/pendulum.dnd) compiled into this executable by dyson_add_network(), driving
# a pendulum model written here by hand. Build it against an installed Dyson:
#
#   cmake -S examples/embedding -B build-embedding -G Ninja -DCMAKE_PREFIX_PATH=/opt/dyson
#   cmake --build build-embedding && build-embedding/pendulum_embedding > trace.csv
cmake_minimum_required(VERSION 3.25)
project(pendulum_embedding LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Dyson 0.1 REQUIRED)

# The DND file: the pendulum example's, unless told another.
set(PENDULUM_DND ${CMAKE_CURRENT_SOURCE_DIR}/../pendulum/pendulum.dnd
    CACHE FILEPATH "The DND system to embed")

add_executable(pendulum_embedding main.cpp)
target_compile_options(pendulum_embedding PRIVATE -Wall -Wextra)
# `dyson emit` at build time; again whenever pendulum.dnd, lljc.dnd or pendulum.urdf change.
dyson_add_network(pendulum_embedding ${PENDULUM_DND})
