// The "test_crash_on_register" plugin: segfaults in register_stages, as a plugin with a bug in its
// entry would. For the plugin scan's crash isolation; built into its own folder
// (<build>/test-plugins-crash-on-register), never among the real plugins, never installed.
#include <visionpipe/visionpipe.hpp>

#include "crash.hpp"

VISIONPIPE_PLUGIN("test_crash_on_register", "0.1.0", "segfaults while registering its stages") {
  (void)registrar;
  visionpipe_test::crash("segv");
}
