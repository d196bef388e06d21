# tests of tools/
add_subdirectory(report)
