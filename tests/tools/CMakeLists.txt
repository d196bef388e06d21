# tests of tools/
