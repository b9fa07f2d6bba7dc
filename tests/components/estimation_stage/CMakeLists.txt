rsms_add_test(rsms_estimation_stage_tests SOURCES estimation_stage_test.cpp ../../support/allocation_counter.cpp
              DEPS rsms_estimation_stage rsms_simulation)
