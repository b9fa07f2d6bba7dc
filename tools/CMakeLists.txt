# Ground tools: the rsms command line. The only place that wires everything together.
add_subdirectory(pai)
add_subdirectory(run)
add_subdirectory(recording)
add_subdirectory(calibration)
add_subdirectory(rsms)
