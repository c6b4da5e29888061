# The eval plugin's stage families, a folder each (as plugins/eval/ names them: detection*, disparity*, position*).
add_subdirectory(detection)
add_subdirectory(disparity)
add_subdirectory(position)
