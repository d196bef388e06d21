# tests of the terminal module
