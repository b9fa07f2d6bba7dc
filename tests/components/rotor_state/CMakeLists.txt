# rsms_rotor_state_tests: the rotor-state core (issue 18). One source per line so that additions do not collide.
rsms_add_test(rsms_rotor_state_tests
  SOURCES
    blade_filter_test.cpp
    filter_vs_revolution_fit_test.cpp
    multi_blade_stage_test.cpp
    multi_blade_transform_test.cpp
    rotor_coordinates_test.cpp
    rotor_state_config_test.cpp
    rotor_state_stage_test.cpp
  DEPS
    rsms_rotor_state
    rsms_rotor_state_config
    rsms_rotor_state_stage
    rsms_estimation  # the per-revolution fit the filter is compared with
)
target_compile_definitions(rsms_rotor_state_tests PRIVATE
  RSMS_ROTOR_STATE_DOCS="${PROJECT_SOURCE_DIR}/components/rotor_state/docs/README.md")
# The component on a real DDS bus (its own domain and partition per test process, loopback).
rsms_add_test(rsms_rotor_state_component_tests SOURCES rotor_state_component_test.cpp
              DEPS rsms_rotor_state_component rsms_rotor_state_config)
