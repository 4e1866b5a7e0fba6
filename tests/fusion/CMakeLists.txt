# The fusion family: the rules' math and the evaluation metrics (unit), the nodes through the harness,
# the trainer and the train/eval/compare commands (integration).
percept_test(test_fusion_math unit
  test_fusion_math.cpp
  test_eval_metrics.cpp
  test_eval_faces.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/eval_metrics.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/eval_faces.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/csv_cells.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/compare_bootstrap.cpp)
target_include_directories(test_fusion_math PRIVATE ${PROJECT_SOURCE_DIR}/apps/percept)
target_link_libraries(test_fusion_math PRIVATE percept_fusion_math percept_scene)

percept_test(test_fusion integration
  test_fusion_rules.cpp
  test_bayes_av.cpp
  test_likelihood_trainer.cpp
  test_fusion_cli.cpp)
target_link_libraries(test_fusion PRIVATE percept_fusion_math PkgConfig::SNDFILE percept::dsp)
add_dependencies(test_fusion percept_fusion percept_audio percept_sim)
