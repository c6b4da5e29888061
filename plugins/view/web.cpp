#include "web.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <chrono>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace visionpipe::view {

namespace {

constexpr std::string_view kBoundary = "visionpipe-frame";

// The page: the current frame first (so that it is on screen once the page has loaded), then the
// stream in its place; the buttons post to the control endpoints and show the state they return.
constexpr std::string_view kPage = R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>visionpipe view</title>
<style>
body { margin: 0; background: #202020; color: #e0e0e0; font: 14px sans-serif; }
#bar { padding: 6px; } button { margin-right: 6px; } #view { display: block; }
</style></head>
<body>
<div id="bar"><button id="pause">pause</button><button id="step">step</button><button id="resume">resume</button><button id="quit">quit</button><span id="state"></span></div>
<img id="view" src="/frame.jpg" alt="the latest frame">
<script>
const state = document.getElementById('state');
function show(s) { state.textContent = 'frame ' + s.frame_index + ', ' + s.state; }
for (const action of ['pause', 'step', 'resume', 'quit'])
  document.getElementById(action).onclick = () =>
    fetch('/' + action, {method: 'POST'}).then(r => r.json()).then(show);
window.addEventListener('load', () => {
  document.getElementById('view').src = '/stream';
  setInterval(() => fetch('/status').then(r => r.json()).then(show).catch(() => {}), 500);
});
</script>
</body></html>
)html";

}  // namespace

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return ::inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

void WebView::Params::declare(ParamBinder<Params>& b) {
  b.field("port", &Params::port, "TCP port to listen on (0: a free one, logged)").range(0, 65535);
  b.field("host", &Params::host, "address to listen on; other than loopback needs allow_remote")
      .check(checks::non_empty());
  b.field("allow_remote", &Params::allow_remote,
          "allow a host other than loopback (the page has no authentication: anyone who reaches it sees the view)");
  b.field("jpeg_quality", &Params::jpeg_quality, "JPEG quality of the frames served").range(1, 100);
  b.field("start_paused", &Params::start_paused, "pause after the first frame (step or resume from the page)");
  b.field("hold_at_end", &Params::hold_at_end, "keep serving the last frame after the stream ends, until quit or Ctrl-C");
  declare_compose_params(b);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.allow_remote && !is_loopback_host(p.host))
      issues.push_back({"host", "'" + p.host +
                                    "' is not a loopback address: the view would be reachable from other machines; set "
                                    "allow_remote: true to allow it"});
  });
}

WebView::WebView(const Params& params)
    : params_(params), loop_(params, params.start_paused), latest_(params.jpeg_quality) {}

WebView::~WebView() { stop_server(); }

std::string WebView::status_json() const {
  nlohmann::json j;
  j["frame_index"] = loop_.last_frame_index();
  j["frames_shown"] = loop_.frames_shown();
  j["state"] = loop_.playback().state();
  return j.dump();
}

void WebView::add_routes() {
  httplib::Server& s = *server_;
  s.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    ++requests_;
    res.set_content(std::string(kPage), "text/html; charset=utf-8");
  });
  s.Get("/status", [this](const httplib::Request&, httplib::Response& res) {
    ++requests_;
    res.set_header("Cache-Control", "no-store");
    res.set_content(status_json(), "application/json");
  });
  s.Get("/frame.jpg", [this](const httplib::Request&, httplib::Response& res) {
    ++requests_;
    const LatestJpeg::Snapshot snapshot = latest_.latest();
    res.set_header("Cache-Control", "no-store");
    if (!snapshot.jpeg) {
      res.status = 503;
      res.set_content("no frame yet\n", "text/plain");
      return;
    }
    res.set_header("X-Frame-Index", std::to_string(snapshot.frame_index));
    res.set_content(*snapshot.jpeg, "image/jpeg");
  });
  s.Get("/stream", [this](const httplib::Request&, httplib::Response& res) {
    ++requests_;
    ++stream_clients_;
    res.set_header("Cache-Control", "no-store");
    auto sent = std::make_shared<std::uint64_t>(0);
    res.set_chunked_content_provider(
        "multipart/x-mixed-replace; boundary=" + std::string(kBoundary),
        [this, sent](size_t /*offset*/, httplib::DataSink& sink) {
          // Waits in short slices, so that a closing server ends the stream promptly.
          LatestJpeg::Snapshot snapshot = latest_.wait_newer(*sent, std::chrono::milliseconds(200));
          if (latest_.closed()) {
            sink.done();
            return true;
          }
          if (!snapshot.jpeg) return true;  // nothing newer yet: called again
          *sent = snapshot.sequence;
          const std::string head = "--" + std::string(kBoundary) + "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                                   std::to_string(snapshot.jpeg->size()) + "\r\nX-Frame-Index: " +
                                   std::to_string(snapshot.frame_index) + "\r\n\r\n";
          return sink.write(head.data(), head.size()) && sink.write(snapshot.jpeg->data(), snapshot.jpeg->size()) &&
                 sink.write("\r\n", 2);
        });
  });
  auto control = [this](void (Playback::*action)()) {
    return [this, action](const httplib::Request&, httplib::Response& res) {
      ++requests_;
      (loop_.playback().*action)();
      res.set_content(status_json(), "application/json");
    };
  };
  s.Post("/pause", control(&Playback::pause));
  s.Post("/resume", control(&Playback::resume));
  s.Post("/step", control(&Playback::step));
  s.Post("/quit", control(&Playback::quit));
}

void WebView::open(const OpenContext& ctx) {
  open_context_ = &ctx;
  server_ = std::make_unique<httplib::Server>();
  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, which lets a second server bind a
  // port in use and share its clients silently.
  server_->set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  add_routes();
  if (params_.port == 0) {
    bound_port_ = server_->bind_to_any_port(params_.host);
    if (bound_port_ < 0) VP_THROW("cannot listen on " << params_.host << " (any port): is the address this machine's?");
  } else {
    if (!server_->bind_to_port(params_.host, params_.port))
      VP_THROW("cannot listen on " << params_.host << ":" << params_.port
                                   << " (port in use, or not this machine's address?); port: 0 picks a free one");
    bound_port_ = params_.port;
  }
  auto listening_ended = std::make_shared<std::atomic<bool>>(false);
  server_thread_ = std::thread([this, listening_ended] {
    server_->listen_after_bind();
    listening_ended->store(true);
  });
  // stop() only stops a server that is running: wait until it is, so that close() cannot hang.
  while (!server_->is_running() && !listening_ended->load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (listening_ended->load()) VP_THROW("the HTTP server on " << params_.host << ":" << bound_port_ << " stopped at once");
  const std::string host = params_.host.find(':') != std::string::npos ? "[" + params_.host + "]" : params_.host;
  url_ = "http://" + host + ":" + std::to_string(bound_port_) + "/";
  ctx.log(LogLevel::kInfo, "live view at " + url_);
}

void WebView::process(ProcessContext& ctx) {
  loop_.process(ctx, [&](const cv::Mat& view) { latest_.publish(view, ctx.frame_index()); });
}

void WebView::stop_server() {
  latest_.close();
  if (server_) server_->stop();
  if (server_thread_.joinable()) server_thread_.join();
}

void WebView::close() {
  if (params_.hold_at_end && server_ && open_context_ && !loop_.playback().quit_requested() &&
      !open_context_->stop_requested()) {
    open_context_->log(LogLevel::kInfo, "the stream has ended; " + url_ + " stays open until quit or Ctrl-C");
    loop_.playback().wait_for_quit([this] { return open_context_->stop_requested(); });
  }
  stop_server();
}

Metrics WebView::metrics() const {
  Metrics m;
  loop_.add_metrics(m);
  const double encoded = static_cast<double>(latest_.encoded_count());
  m.values["requests_count"] = static_cast<double>(requests_.load());
  m.values["stream_clients_count"] = static_cast<double>(stream_clients_.load());
  m.values["jpeg_encoded_count"] = encoded;
  m.values["jpeg_encode_mean_ms"] = encoded > 0 ? latest_.encode_ms_total() / encoded : std::nan("");
  return m;
}

}  // namespace visionpipe::view
