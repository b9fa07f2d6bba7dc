# The Asio runtime: io_context, strands, termination signals; real-time scheduling.
rsms_add_library(rsms_platform_runtime SOURCES runtime.cpp realtime.cpp DEPS Boost::boost Threads::Threads)
