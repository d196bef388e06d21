# The pure core (Eigen, std; SuiteSparse for graphs) and its adapters, one target each.
add_subdirectory(core)
add_subdirectory(graph)
add_subdirectory(settings)
add_subdirectory(potential)
add_subdirectory(terminal)
add_subdirectory(codec)
