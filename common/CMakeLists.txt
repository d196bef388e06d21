# The pure core (Eigen, std; SuiteSparse for graphs) and its adapters, one target each.
add_subdirectory(core)
add_subdirectory(settings)
add_subdirectory(graph)
add_subdirectory(potential)
add_subdirectory(codec)
