# The Asio runtime: io_context, strands, termination signals.
rsms_add_library(rsms_platform_runtime SOURCES runtime.cpp DEPS Boost::boost Threads::Threads)
