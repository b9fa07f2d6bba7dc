# The multi-host lab on one machine (network namespaces, veths, a bridge): the multi-host tests and the fault
# campaign's network partition. Ground side; needs root at run time.
rsms_add_library(rsms_netlab SOURCES netns_lab.cpp)
