# Scene simulator: the shared FFT (core/dsp) and the room acoustics (plugins/sim/acoustics).
percept_test(test_acoustics unit
  test_dsp.cpp
  test_acoustics.cpp
  test_renderer.cpp)
target_link_libraries(test_acoustics PRIVATE percept_acoustics)

# Seconds of RIR generation: the T60 sweep.
percept_test(test_acoustics_accuracy accuracy
  test_acoustics_accuracy.cpp)
target_link_libraries(test_acoustics_accuracy PRIVATE percept_acoustics)
