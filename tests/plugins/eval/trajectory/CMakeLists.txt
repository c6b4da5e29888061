visionpipe_add_test(plugin_eval_trajectory_test SOURCES eval_trajectory_test.cpp)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_trajectory_test visionpipe_plugin_eval)

# In a timed pipeline with sim.scene sources, through the CLI.
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(plugin_eval_trajectory_pipeline_test SOURCES eval_trajectory_pipeline_test.cpp
                      LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(plugin_eval_trajectory_pipeline_test visionpipe_plugin_eval visionpipe_plugin_sim visionpipe)
endif()
