# components: see ../shared/design/ARCHITECTURE.md §3 for what belongs here.
add_subdirectory(acquisition)
add_subdirectory(estimation)
add_subdirectory(smart_camera)
add_subdirectory(rotor_state)
