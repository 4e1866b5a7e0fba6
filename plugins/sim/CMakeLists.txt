add_subdirectory(acoustics)
