// visionpipe SDK: versions.
//
// kApiVersion is the plugin ABI/API version. A plugin built against a different kApiVersion is
// refused at load time with a message naming the file and both versions. Bump it on any change to
// an SDK class layout, virtual table or packet type layout.
#pragma once

namespace visionpipe {

// 2: ParamIssue gained a severity (ParamBinder::warn_check).
// 3: ParamSpec gained may_not_exist (validate checks input paths).
//    Contract gained `metrics` (MetricSpec: the metrics a stage declares).
//    StageInfo and ParamSpec gained deprecated names (renames keep the old name for one release).
// 4: time. PortSpec gained an input policy, arrays and a queue capacity; Contract gained `timed`;
//    Stage gained next_timestamp_ns(); ProcessContext gained packets(); PacketTypeInfo gained
//    an interpolation.
// 5: output arrays. PortSpec/OutputPort gained `array` for outputs and `numbered_aliases`;
//    OpenContext gained set_output_size(); ProcessContext gained emit_at().
// 6: runtime profiles, frames, packet codecs, points with uncertainty. ParamSpec gained
//    `reconfigurable` and `frame_name` (ParamBuilder::frame_name); StageInfo gained `reconfigure`
//    (a stage's reconfigure(const OpenContext&, const Params&), called between frames);
//    OpenContext gained frames() (the pipeline's FrameTree, frames.hpp); the `scalar` packet type
//    (Scalar). PacketTypeInfo gained layout_version, encode and decode (codec.hpp), every SDK
//    type a Codec; Points3D gained a covariance per point.
// 7: processes. PortSpec gained `type_param` (a port typed by a string parameter of the node;
//    AnyInputPort::type_param, TypedByParamOutputPort); Contract gained `topics` (TopicSpec: a
//    topic between processes, checked across pipeline files); OpenContext gained packet_type()
//    (the registry's entry for a type: its codec).
// 8: ProcessContext gained end_run() (a sink ends the run cleanly: a viewer's `q`); OpenContext
//    gained stop_requested() (valid until close() returns: a stage waiting in close()).
inline constexpr int kApiVersion = 8;
inline constexpr const char* kVersion = "0.1.0";

}  // namespace visionpipe
