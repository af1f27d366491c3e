wt_library(wt_aqm
  amplitude_nonlinearity.cpp
  animation_quality_metric.cpp
  cortex_transform.cpp
  display_model.cpp
  fft.cpp
  gabor_threshold.cpp
  global_contrast.cpp
  human_thresholds.cpp
  mirror_padding.cpp
  probability_summation.cpp
  spatio_velocity_csf.cpp
  threshold_elevation.cpp
  viewing_conditions.cpp)
target_link_libraries(wt_aqm PUBLIC wt_util PRIVATE PkgConfig::FFTW3F)
# sqrt without the errno branch, and -O3's cost model at -O2 too, let the per-pixel loops
# vectorise. Results are unchanged: IEEE sqrt either way, no reassociation, no fast-math.
set_source_files_properties(animation_quality_metric.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fvect-cost-model=dynamic")
