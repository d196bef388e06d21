# Mirrors common/
add_subdirectory(core)
add_subdirectory(graph)
add_subdirectory(settings)
add_subdirectory(potential)
add_subdirectory(terminal)
add_subdirectory(codec)
