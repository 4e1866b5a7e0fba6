# A plugin built outside the Percept tree, against an installed SDK:
#   cmake -S examples/out_of_tree -B build-loudness -DCMAKE_PREFIX_PATH=<Percept prefix>
#   cmake --build build-loudness
#   PERCEPT_PLUGIN_PATH=build-loudness/lib/percept <prefix>/bin/percept inspect loudness
cmake_minimum_required(VERSION 3.25)
project(percept_loudness VERSION 1.0.0 LANGUAGES CXX)

find_package(Percept 0.1 REQUIRED)

percept_add_plugin(percept_loudness SOURCES loudness.cpp)
