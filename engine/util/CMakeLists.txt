# The layer below every stage: errors, vector types, the worker pool, timing. Uses none of them.
add_library(wt_util INTERFACE)
target_include_directories(wt_util INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(wt_util INTERFACE Imath::Imath Threads::Threads TBB::tbb)
