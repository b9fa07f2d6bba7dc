rsms_add_test(rsms_estimation_component_tests SOURCES estimation_component_test.cpp
              DEPS rsms_estimation_component rsms_simulation rsms_rotor_model)
