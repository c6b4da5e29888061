visionpipe_add_test(plugin_eval_position_test SOURCES eval_position_test.cpp)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_position_test visionpipe_plugin_eval)

# In a timed pipeline with sim.scene sources, truth matched by timestamp, through the CLI.
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(plugin_eval_position_pipeline_test SOURCES eval_position_pipeline_test.cpp
                      LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(plugin_eval_position_pipeline_test visionpipe_plugin_eval visionpipe_plugin_sim visionpipe)
endif()
