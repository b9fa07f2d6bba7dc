# components/rotor_state: the rotor state for rotor-state-feedback computers (issue 18): the multi-blade transform,
# the Kalman filter over each blade angle's harmonic model, and the single-blade estimate. Pure: Eigen only (no I/O,
# no clock, no DDS). One source per line so that additions do not collide.
rsms_add_library(rsms_rotor_state
  SOURCES
    blade_filter.cpp
    harmonic_filter.cpp
    multi_blade_transform.cpp
    rotor_coordinates.cpp
  DEPS
    Eigen3::Eigen
)

# The stage on wire values (BladeState in, RotorState out): the data path's adapter around the core.
rsms_add_library(rsms_rotor_state_stage SOURCES rotor_state_stage.cpp rotor_state_wire.cpp multi_blade_stage.cpp DEPS rsms_rotor_state rsms_idl rsms_platform_dds)

# Its configuration (the parameter table, YAML through platform/config): apart, so that the core stays Eigen only.
rsms_add_library(rsms_rotor_state_config SOURCES rotor_state_config.cpp DEPS rsms_rotor_state_stage rsms_platform_config)

# The rotor-state component: the Asio/DDS shell around the stage.
rsms_add_library(rsms_rotor_state_component SOURCES rotor_state_component.cpp
                 DEPS rsms_rotor_state_stage rsms_platform_dds rsms_platform_runtime)
