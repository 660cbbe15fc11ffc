repmon_add_module(monitor
  SOURCES
    src/grid.cpp
    src/bandwidth.cpp
    src/density.cpp
    src/density2d.cpp
    src/gaussian_smoothing.cpp
    src/distance.cpp
    src/sample_distance.cpp
    src/features.cpp
    src/friction_fit.cpp
    src/indicators.cpp
    src/cusum.cpp
    src/special_functions.cpp
    src/weighting.cpp
    src/discriminant.cpp
    src/speed_binned.cpp
    src/sech_tanh_fit.cpp
    src/detection.cpp
    src/shared_grid.cpp
    src/rank_correlation.cpp
    src/pipeline.cpp
    src/pipeline_steps.cpp
    src/online_pipeline.cpp
  PUBLIC_LIBS repmon::core Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres)
