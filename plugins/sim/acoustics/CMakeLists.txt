# percept_acoustics: room acoustics for the scene simulator (image-source RIRs of shoebox rooms,
# Schroeder decay analysis, moving-source rendering). Static, linked by the simulator plugin.
add_library(percept_acoustics STATIC
  fractional_delay.cpp
  image_source.cpp
  renderer.cpp
  room.cpp
  schroeder.cpp)
# Headers are included as "acoustics/room.hpp".
target_include_directories(percept_acoustics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>)
target_link_libraries(percept_acoustics PUBLIC percept_dsp PRIVATE fmt::fmt)
set_target_properties(percept_acoustics PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The tap loop of every image (10⁵ per RIR) is worth vectorizing in every build type; GCC's -O2 cost
# model leaves it scalar. Vectorizing it changes no result: each tap is one independent sum.
set_source_files_properties(fractional_delay.cpp PROPERTIES COMPILE_OPTIONS "-O3")
