// view.web — serves the live view (view.window's composition, compose.hpp) to a browser, from an
// embedded HTTP server (Debian's cpp-httplib) on its own threads.
//
// Purpose: watching a run where no display exists (a server, CI, a robot): open the logged URL.
// Endpoints: GET /            a page showing the stream, with pause / step / resume / quit buttons
//            GET /stream      MJPEG (multipart/x-mixed-replace) of the latest composed frame
//            GET /frame.jpg   the latest composed frame (503 before the first); header X-Frame-Index
//            GET /status      {"frame_index", "frames_shown", "state"} as JSON
//            POST /pause, /resume, /step, /quit   as view.window's keys space, n and q
// Never blocks the pipeline on a client: process() composes and hands the frame over (a copy);
// the HTTP threads JPEG-encode it on demand, once per frame however many clients, and a slow or
// absent client only ever gets the newest frame (latest frame wins, nothing is queued). Only
// pausing blocks the stream, on purpose: process() waits while paused, which back-pressures the
// graph. Quit ends the run cleanly (ProcessContext::end_run()): the frames in flight finish.
// Listens on `host` (default 127.0.0.1, loopback only); any other address needs
// `allow_remote: true`, a validation error naming `host` otherwise (the page has no
// authentication). `port: 0` picks a free port; the URL is logged either way. With `hold_at_end`
// the server stays up after the last frame until quit or Ctrl-C.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe view.web`.
// Errors:   open: the address cannot be bound (names host and port).
//
//   - id: view
//     stage: view.web
//     params: {port: 8090}
//     inputs: {images: [scene.image.0], detections: [scene.boxes.0]}
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <visionpipe/visionpipe.hpp>

#include "latest_jpeg.hpp"
#include "view_inputs.hpp"

namespace httplib {
class Server;
}

namespace visionpipe::view {

// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool is_loopback_host(const std::string& host);

class WebView final : public Stage {
 public:
  static constexpr std::string_view kName = "view.web";
  static constexpr std::string_view kSummary =
      "serves the live view (tiled images and overlays) to a browser: MJPEG over an embedded HTTP server";

  struct Params : ComposeOptions {
    int port = 0;
    std::string host = "127.0.0.1";
    bool allow_remote = false;
    int jpeg_quality = 80;
    bool start_paused = false;
    bool hold_at_end = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return view_contract()
        .metric("requests_count", "count", MetricGoal::kNone, "HTTP requests answered (pages, frames, buttons)")
        .metric("stream_clients_count", "count", MetricGoal::kNone, "MJPEG streams opened")
        .metric("jpeg_encoded_count", "count", MetricGoal::kNone, "frames JPEG-encoded (once per frame a client asked for)")
        .metric("jpeg_encode_mean_ms", "ms", MetricGoal::kLower, "mean time to JPEG-encode a composed frame");
  }

  explicit WebView(const Params& params);
  ~WebView() override;
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

  // After open(): the port listened on (the one picked for port 0).
  int bound_port() const { return bound_port_; }

 private:
  void add_routes();
  std::string status_json() const;
  void stop_server();

  Params params_;
  ViewLoop loop_;
  LatestJpeg latest_;
  std::unique_ptr<httplib::Server> server_;
  std::thread server_thread_;
  const OpenContext* open_context_ = nullptr;
  int bound_port_ = 0;
  std::string url_;
  std::atomic<std::uint64_t> requests_{0}, stream_clients_{0};
};

}  // namespace visionpipe::view
