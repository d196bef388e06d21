# tests of the graph module
