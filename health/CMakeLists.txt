# health: watchdogs and monitors (airborne). Today: the interim window assessment used by `rsms run`.
rsms_add_library(rsms_health SOURCES window_health.cpp DEPS)
