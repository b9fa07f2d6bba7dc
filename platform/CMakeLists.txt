# platform: see ../shared/design/ARCHITECTURE.md §3 for what belongs here.
add_subdirectory(dds)
add_subdirectory(runtime)
add_subdirectory(links)
add_subdirectory(config)
