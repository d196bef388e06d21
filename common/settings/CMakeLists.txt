# filled in by the settings module
