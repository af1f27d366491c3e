wt_test(aqm_test
  spatio_velocity_csf_test.cpp
  cortex_transform_test.cpp
  threshold_elevation_test.cpp
  probability_summation_test.cpp
  display_model_test.cpp
  viewing_conditions_test.cpp
  mirror_padding_test.cpp
  animation_quality_metric_test.cpp
  calibration_test.cpp
  dark_frames_test.cpp
  human_thresholds_test.cpp)
target_link_libraries(aqm_test PRIVATE wt_aqm)
