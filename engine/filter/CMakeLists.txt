wt_library(wt_filter motion_compensated_filter.cpp coverage_antialiasing.cpp filter_quality.cpp)
target_link_libraries(wt_filter PUBLIC wt_warp wt_texture)
# -O3's cost model at -O2 too lets the projections of a run of pixels vectorise; results are
# unchanged (IEEE arithmetic, no reassociation, no fast-math).
set_source_files_properties(motion_compensated_filter.cpp PROPERTIES COMPILE_OPTIONS "-fvect-cost-model=dynamic")
