# programs
add_subdirectory(bench)
add_subdirectory(launch)
