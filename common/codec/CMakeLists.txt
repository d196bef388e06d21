# filled in by the codec module
