# The Pilot Acoustic Indicator stand-in's display model (pure; `rsms pai` wires it to DDS).
rsms_add_library(rsms_pai SOURCES pai_model.cpp DEPS rsms_idl rsms_platform_dds)
