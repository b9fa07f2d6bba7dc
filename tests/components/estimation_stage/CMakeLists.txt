rsms_add_test(rsms_estimation_stage_tests SOURCES estimation_stage_test.cpp ../../support/allocation_counter.cpp
              DEPS rsms_estimation_stage rsms_simulation)
# The DEGRADED mode in the chain: simulated cameras on real ptys, the acquisition component, the stage.
rsms_add_test(rsms_camera_loss_chain_tests SOURCES camera_loss_chain_test.cpp
              DEPS rsms_run rsms_estimation_stage rsms_rotor_model)
