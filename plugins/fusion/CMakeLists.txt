find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# The family's math without any node (evidence, estimates, likelihood tables, soft posteriors, the
# motion model, training, period truth, heat maps), so that the tests and `percept eval` call it
# directly. Static and position-independent, like percept_audio_dsp.
add_library(percept_fusion_math STATIC
  evidence.cpp estimate.cpp likelihood_tables.cpp soft_posterior.cpp transition_kernel.cpp table_accumulator.cpp period_truth.cpp
  heat_map.cpp)
target_include_directories(percept_fusion_math PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(percept_fusion_math PUBLIC percept::core PRIVATE fmt::fmt yaml-cpp opencv_imgproc opencv_imgcodecs)
set_target_properties(percept_fusion_math PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_fusion
  SOURCES library.cpp fusion_node.cpp trained_tables.cpp
          bayes_av.cpp product_av.cpp product.cpp weighted_sum.cpp max_rule.cpp audio_only.cpp vision_only.cpp bayes_filter.cpp
          likelihood_trainer.cpp split_estimate.cpp histogram_mix.cpp
  LIBRARIES percept_fusion_math)
