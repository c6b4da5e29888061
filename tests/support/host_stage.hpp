// A stage registered by the test or benchmark program itself (Registry::add_stage), built by a
// factory without parameters: for probes and sources that must share state with the test.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include <visionpipe/plugin.hpp>

namespace vp_test {

inline visionpipe::StageInfo host_stage(std::string name, visionpipe::Contract contract,
                                        std::function<std::unique_ptr<visionpipe::Stage>()> make,
                                        std::string summary = "registered by the test program") {
  visionpipe::StageInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.contract = std::move(contract);
  info.create = [make = std::move(make)](const visionpipe::ParamValues&) { return make(); };
  return info;
}

}  // namespace vp_test
