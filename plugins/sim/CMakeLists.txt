add_subdirectory(acoustics)
add_subdirectory(scene)
# The simulator's nodes: a scene's audio live in a pipeline, and a recording's truth.csv as packets.
percept_add_plugin(percept_sim
  SOURCES library.cpp sim_ceiling_camera.cpp sim_head_camera.cpp sim_microphones.cpp truth_source.cpp
  LIBRARIES percept_scene)
