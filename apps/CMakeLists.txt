add_subdirectory(percept)
