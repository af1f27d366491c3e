add_subdirectory(scene)
add_subdirectory(trace)
add_subdirectory(aqm)
