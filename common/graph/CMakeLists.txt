# filled in by the graph module
