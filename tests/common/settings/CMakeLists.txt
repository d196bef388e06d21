# tests of the settings module
