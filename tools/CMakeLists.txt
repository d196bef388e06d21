# programs
add_subdirectory(bench)
add_subdirectory(launch)
add_subdirectory(report)
