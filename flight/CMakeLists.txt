# rsms_deployment (airborne): the deployment configuration, one file per computer (docs/README.md): its tables on
# platform/config, the link budget of every serial link, the checks at load (files, devices), and what it gives each
# component's configuration (deployment_links). It composes the configurations of the components it deploys, so it
# links them: the acquisition codecs (frame sizes), the acquisition component's and trigger input's configurations,
# health's table (the `health:` section) and platform/dds's participant options.
rsms_add_library(rsms_deployment SOURCES link_budget.cpp device_access.cpp deployment_config.cpp deployment_links.cpp
  DEPS rsms_platform_config rsms_acquisition rsms_acquisition_component rsms_trigger_input rsms_health_config rsms_platform_dds)

# rsms-flight: the flight executable, airborne libraries only (the ground tool is tools/rsms). In an airborne folder,
# so the configure-time layering check (cmake/RsmsLayering.cmake) refuses a ground target in its link closure.
# flight_chain: the role's components composed from the file (acquisition, estimation, health on DDS).
add_executable(rsms-flight rsms_flight_main.cpp flight_chain.cpp)
target_link_libraries(rsms-flight PRIVATE rsms_deployment rsms_estimation_component rsms_health_component
  rsms_health_acquisition rsms_platform_runtime rsms_project_options)
set_target_properties(rsms-flight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS rsms-flight RUNTIME DESTINATION bin)  # beside rsms (packaging/, docs/install.md)
