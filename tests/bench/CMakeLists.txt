# The latency tool and the host-chain scaling tool of the performance suite, run for a few hundred samples (correctness of its report only:
# the speed targets are the benchmarks' business, never a timed unit test's).
rsms_add_test(rsms_bench_tests SOURCES e2e_latency_test.cpp chain_scaling_test.cpp DEPS)
target_compile_definitions(rsms_bench_tests PRIVATE RSMS_E2E_LATENCY_PATH="$<TARGET_FILE:rsms_e2e_latency>"
  RSMS_THROUGHPUT_PATH="$<TARGET_FILE:rsms_acquisition_throughput>")
add_dependencies(rsms_bench_tests rsms_e2e_latency rsms_acquisition_throughput)
