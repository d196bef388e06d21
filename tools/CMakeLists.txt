# programs
add_subdirectory(scenario)
add_subdirectory(bench)
add_subdirectory(keys)
add_subdirectory(launch)
add_subdirectory(record)
add_subdirectory(report)
add_subdirectory(experiments)
add_subdirectory(fuzz)
