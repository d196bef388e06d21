# tests of tools/
add_subdirectory(report)
add_subdirectory(record)
add_subdirectory(launch)
add_subdirectory(bench)
add_subdirectory(scenario)
add_subdirectory(fuzz)
add_subdirectory(keys)
add_subdirectory(profile)
