# An out-of-tree visionpipe plugin: find the installed package, add the plugin, done.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<visionpipe prefix>
#   cmake --build build
#   visionpipe plugins --plugin-path build/plugins
cmake_minimum_required(VERSION 3.25)
project(hello_plugin VERSION 0.1.0 LANGUAGES CXX)

find_package(visionpipe 0.1 REQUIRED)

# Builds build/plugins/visionpipe-hello.so; `cmake --install` puts it in <prefix>/lib/visionpipe/plugins.
visionpipe_add_plugin(hello SOURCES hello.cpp)
