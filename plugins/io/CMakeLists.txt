percept_add_plugin(percept_io SOURCES
  library.cpp records.cpp csv_sink.cpp jsonl_sink.cpp tee.cpp throttle.cpp synthetic_source.cpp recorder.cpp player.cpp)
