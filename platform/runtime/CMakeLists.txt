# The Asio runtime: io_context, strands, termination signals; real-time scheduling; the shipped data files'
# location relative to the executable.
rsms_add_library(rsms_platform_runtime SOURCES runtime.cpp realtime.cpp data_paths.cpp DEPS Boost::boost Threads::Threads)
