# Examples built with the project: a vehicle driver's template (driver/).
add_subdirectory(driver)
