#include "web.hpp"
#include "window.hpp"

VISIONPIPE_PLUGIN("view", "0.1.0", "live view of a running pipeline: a HighGUI window, or a page served to a browser") {
  registrar.add<visionpipe::view::WindowView>();
  registrar.add<visionpipe::view::WebView>();
}
