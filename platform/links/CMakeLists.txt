# rsms_platform_links: serial port and UDP links on Boost.Asio (header-only in Boost 1.74; needs threads).
rsms_add_library(rsms_platform_links SOURCES serial_link.cpp udp_link.cpp DEPS Boost::boost Threads::Threads)
