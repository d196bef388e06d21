# tests of the codec module
