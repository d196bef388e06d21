# tests of the potential module
