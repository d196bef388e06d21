# filled in by the potential module
