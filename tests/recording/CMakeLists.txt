# Serialization of messages and the recording file format (core), the recorder and player nodes
# (plugins/io), and `percept record` / `percept info`.
percept_test(test_recording unit
  test_serialization.cpp
  test_golden_bytes.cpp
  test_recording_file.cpp)
percept_test(test_recording_nodes integration
  test_recorder_player.cpp
  test_record_cli.cpp)
