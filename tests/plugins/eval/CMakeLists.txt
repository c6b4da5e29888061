# The eval plugin's stage families, a folder each (as plugins/eval/ names them: angle*, detection*, disparity*, position*, top_view*, trajectory*).
add_subdirectory(angle)
add_subdirectory(detection)
add_subdirectory(disparity)
add_subdirectory(position)
add_subdirectory(top_view)
add_subdirectory(trajectory)
