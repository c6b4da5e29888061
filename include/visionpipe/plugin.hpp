// visionpipe SDK: plugin entry point and stage registration.
//
// A plugin is a shared library with exactly one exported entry symbol, `visionpipe_plugin`
// (a Boost.DLL alias), returning a PluginDescriptor: plugin name, version, the SDK API version it
// was built against, and a function that registers its stages. The core reads api_version before
// calling anything else and refuses a mismatch. Nothing relies on static initialisers.
//
//   VISIONPIPE_PLUGIN("io", "0.1.0", "image and video sources and sinks") {
//     registrar.add<ImageSequence>();
//   }
//
// A stage class registered with add<S>() provides:
//   static constexpr std::string_view kName = "family.stage_name";
//   static constexpr std::string_view kSummary = "one line";
//   struct Params { ...fields...; static void declare(visionpipe::ParamBinder<Params>&); };
//   static visionpipe::Contract contract();        // ports (params are filled in from Params)
//   explicit S(const Params&);
// and, after a rename, optionally its former registry names, still accepted for one release:
//   static constexpr std::array<std::string_view, 1> kDeprecatedNames{"old_family.old_name"};
// and, when some parameter is reconfigurable, the hook the executor calls between frames when the
// runtime profile changes (stage.hpp, lifecycle 3a):
//   void reconfigure(const visionpipe::OpenContext& ctx, const Params& params);
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <boost/dll/alias.hpp>

#include "visionpipe/codec.hpp"
#include "visionpipe/stage.hpp"
#include "visionpipe/version.hpp"

namespace visionpipe {

using StageFactory = std::function<std::unique_ptr<Stage>(const ParamValues&)>;
// Hands a stage made by the same entry's factory its new parameter values (decoded into its Params).
using StageReconfigure = std::function<void(Stage&, const OpenContext&, const ParamValues&)>;

struct StageInfo {
  std::string name;     // registry name, "family.stage_name"
  std::string summary;  // one line
  Contract contract;
  StageFactory create;
  // Former registry names: a pipeline naming one validates and runs, with a `deprecated` warning
  // that names `name`. The registry refuses an alias that is another stage's name or alias.
  std::vector<std::string> deprecated_names;
  // Set when the stage defines reconfigure(const OpenContext&, const Params&); empty otherwise.
  // The registry refuses a stage with a reconfigurable parameter and no hook.
  StageReconfigure reconfigure = {};
};

struct PacketTypeInfo {
  std::string name;
  std::string doc;
  // Set when the type specialises Interpolation<T>: blends two packets of the type (the result's
  // frame and timestamp are set by the caller).
  std::function<Packet(const Packet& before, const Packet& after, double weight)> interpolate = {};
  // Set when the type specialises Codec<T> (codec.hpp): its layout version and the packet to bytes
  // (envelope included) and back; decode throws visionpipe::Error on bytes it cannot read.
  std::uint32_t layout_version = 0;
  std::function<std::string(const Packet& packet)> encode = {};
  std::function<Packet(std::string_view bytes)> decode = {};
};

// A packet type's registry entry, with its interpolation and codec when it has them.
template <class T>
PacketTypeInfo packet_type_info() {
  PacketTypeInfo info{std::string(PacketTraits<T>::kName), std::string(PacketTraits<T>::kDoc)};
  if constexpr (Interpolable<T>)
    info.interpolate = [](const Packet& before, const Packet& after, double weight) {
      return Packet::make(Interpolation<T>::blend(*before.as<T>(), *after.as<T>(), weight));
    };
  if constexpr (Encodable<T>) {
    info.layout_version = Codec<T>::kLayoutVersion;
    info.encode = [](const Packet& packet) {
      return encode_packet(*packet.as<T>(), packet.frame_index(), packet.timestamp_ns());
    };
    info.decode = [](std::string_view bytes) { return decode_packet<T>(bytes); };
  }
  return info;
}

class Registrar {
 public:
  virtual ~Registrar() = default;
  virtual void add_stage(StageInfo info) = 0;
  virtual void add_packet_type(PacketTypeInfo info) = 0;

  template <class S>
  void add() {
    using P = typename S::Params;
    auto binder = std::make_shared<ParamBinder<P>>();
    P::declare(*binder);
    StageInfo info;
    info.name = std::string(S::kName);
    info.summary = std::string(S::kSummary);
    if constexpr (requires { S::kDeprecatedNames; })
      for (std::string_view old_name : S::kDeprecatedNames) info.deprecated_names.emplace_back(old_name);
    info.contract = S::contract();
    info.contract.params = binder->specs();
    info.contract.check_params = [binder](const ParamValues& v) { return binder->check_all(v); };
    info.create = [binder](const ParamValues& v) -> std::unique_ptr<Stage> {
      return std::make_unique<S>(binder->decode(v));
    };
    if constexpr (requires(S& s, const OpenContext& c, const P& p) { s.reconfigure(c, p); })
      info.reconfigure = [binder](Stage& stage, const OpenContext& ctx, const ParamValues& v) {
        static_cast<S&>(stage).reconfigure(ctx, binder->decode(v));  // made by `create` above
      };
    add_stage(std::move(info));
  }

  template <class T>
  void add_packet_type() {
    add_packet_type(packet_type_info<T>());
  }
};

// Plain data, readable before anything else of the plugin is trusted.
struct PluginDescriptor {
  int api_version;
  const char* name;
  const char* version;
  const char* description;
  void (*register_stages)(Registrar&);
};

using PluginEntryFn = const PluginDescriptor*();
inline constexpr const char* kPluginEntrySymbol = "visionpipe_plugin";

}  // namespace visionpipe

#define VISIONPIPE_PLUGIN(NAME, VERSION, DESCRIPTION)                                       \
  static void visionpipe_register_stages_(::visionpipe::Registrar& registrar);              \
  namespace {                                                                               \
  const ::visionpipe::PluginDescriptor visionpipe_descriptor_{                              \
      ::visionpipe::kApiVersion, NAME, VERSION, DESCRIPTION, &visionpipe_register_stages_}; \
  const ::visionpipe::PluginDescriptor* visionpipe_plugin_entry_() {                        \
    return &visionpipe_descriptor_;                                                         \
  }                                                                                         \
  }                                                                                         \
  BOOST_DLL_ALIAS(visionpipe_plugin_entry_, visionpipe_plugin)                              \
  static void visionpipe_register_stages_(::visionpipe::Registrar& registrar)
