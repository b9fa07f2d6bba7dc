# rsms_platform_config: the one configuration mechanism of every file RSMS reads (airborne): YAML through yaml-cpp
# (yaml_file), the errors that name file, key, value and bound (config_error), the parameter table every
# configuration file declares its keys in (parameter_table). No OpenCV, no Eigen.
rsms_add_library(rsms_platform_config SOURCES config_error.cpp yaml_file.cpp parameter_table.cpp parameter_sections.cpp DEPS yaml-cpp)
