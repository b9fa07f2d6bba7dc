# rsms_estimation: the measurement core (pure C++: Eigen, OpenCV maths; no I/O except the file loaders, which read through platform/config).
# One source per line so that engineers adding files do not collide.
rsms_add_library(rsms_estimation
  SOURCES
    attitude_solver.cpp
    blade_angles.cpp
    calibration_file.cpp
    disk_matcher.cpp
    file_storage_writer.cpp
    harmonics.cpp
    lens_model.cpp
    monocular_estimator.cpp
    outlier_recovery.cpp
    pose_uncertainty.cpp
    sample_estimator.cpp
    target_file.cpp
    target_model.cpp
    triangulator.cpp
  DEPS
    Eigen3::Eigen
    opencv_core
    opencv_calib3d
    rsms_platform_config
)

# The estimation stage on wire values (IDL types in, IDL types out): the data path's adapter around the core.
rsms_add_library(rsms_estimation_stage SOURCES estimation_stage.cpp DEPS rsms_estimation rsms_idl)

# The estimation component: the Asio/DDS shell around the stage.
rsms_add_library(rsms_estimation_component SOURCES estimation_component.cpp
                 DEPS rsms_estimation_stage rsms_platform_dds rsms_platform_runtime)
