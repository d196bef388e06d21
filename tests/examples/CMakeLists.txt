# tests of examples/
add_subdirectory(driver)
