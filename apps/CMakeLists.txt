add_subdirectory(heatnet)
