# filled in by the terminal module
