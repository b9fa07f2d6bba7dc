# rsms_platform_config: the one configuration mechanism of every file RSMS reads (airborne): YAML through yaml-cpp
# (yaml_file), the errors that name file, key, value and bound (config_error). No OpenCV, no Eigen.
rsms_add_library(rsms_platform_config SOURCES config_error.cpp yaml_file.cpp DEPS yaml-cpp)
