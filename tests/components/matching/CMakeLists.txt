# rsms_matching_tests: disk matching, 7-of-8 recovery and the sample estimator, driven by the virtual rig.
rsms_add_test(rsms_matching_tests
  SOURCES sample_estimator_test.cpp recovery_decisions_test.cpp recovery_competition_test.cpp monocular_estimator_test.cpp
          planar_pose_test.cpp
          ../../support/allocation_counter.cpp
  DEPS rsms_estimation rsms_simulation rsms_rotor_model opencv_calib3d)
