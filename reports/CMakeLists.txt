# Report generation: HTML with inline SVG figures drawn by gnuplot.
add_library(swingup_reports report.cpp report_input.cpp html.cpp plot_data.cpp tables.cpp glance.cpp figures.cpp
  distributions.cpp examples.cpp chain_examples.cpp nightly_index.cpp nights.cpp bench_compare.cpp bench_trend.cpp gnuplot.cpp realaigym_page.cpp)
target_include_directories(swingup_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swingup_reports PUBLIC swingup_montecarlo)
