#include "window.hpp"

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>

#include <opencv2/highgui.hpp>

namespace visionpipe::view {

namespace {

constexpr int kEscape = 27;
constexpr int kKeyPollMs = 20;

// Why there is no display to show a window on, or empty when there is one. Asked of Xlib first
// because HighGUI's Qt backend aborts the process when it cannot connect.
std::string no_display_reason() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') return "no display: DISPLAY is not set";
  Display* connection = XOpenDisplay(nullptr);
  if (connection == nullptr) return std::string("no display: cannot connect to the X server at DISPLAY=") + display;
  XCloseDisplay(connection);
  return {};
}

}  // namespace

void WindowView::Params::declare(ParamBinder<Params>& b) {
  b.field("title", &Params::title, "window title (default: the node id)");
  b.field("start_paused", &Params::start_paused, "pause after the first frame (n steps, space resumes)");
  b.field("hold_at_end", &Params::hold_at_end, "keep the window after the stream ends, until q, Esc or Ctrl-C");
  declare_compose_params(b);
}

WindowView::WindowView(const Params& params) : params_(params), loop_(params, params.start_paused) {}

WindowView::~WindowView() { stop_gui(); }

void WindowView::open(const OpenContext& ctx) {
  open_context_ = &ctx;
  if (const std::string reason = no_display_reason(); !reason.empty())
    VP_THROW("view.window needs a display to open its window (" << reason
                                                                << "); where there is none, use view.web, which "
                                                                   "serves the same view to a browser");
  title_ = params_.title.empty() ? ctx.node_id() : params_.title;
  gui_thread_ = std::thread([this] { gui_loop(); });
  std::unique_lock lock(mutex_);
  gui_ready_.wait(lock, [this] { return window_open_ || gui_done_; });
  if (gui_failure_) {
    lock.unlock();
    rethrow_gui_failure();
  }
}

void WindowView::gui_loop() {
  try {
    cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    {
      std::lock_guard lock(mutex_);
      window_open_ = true;
    }
    gui_ready_.notify_all();
    bool shown = false;
    for (;;) {
      cv::Mat frame;
      {
        std::lock_guard lock(mutex_);
        if (closing_) break;
        frame = std::move(pending_);
        pending_.release();
      }
      if (!frame.empty()) {
        cv::imshow(title_, frame);
        shown = true;
      }
      const int key = cv::waitKey(kKeyPollMs);
      if (key >= 0) {
        ++keys_;
        const int k = key & 0xFF;
        if (k == ' ') loop_.playback().toggle_pause();
        else if (k == 'n') loop_.playback().step();
        else if (k == 'q' || k == kEscape) loop_.playback().quit();
      }
      // Closed by the user (the window manager's close button): as q.
      if (shown && cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) loop_.playback().quit();
    }
    cv::destroyWindow(title_);
    cv::waitKey(1);  // lets HighGUI take the window down
  } catch (...) {
    std::lock_guard lock(mutex_);
    gui_failure_ = std::current_exception();
  }
  {
    std::lock_guard lock(mutex_);
    gui_done_ = true;
  }
  gui_ready_.notify_all();
}

void WindowView::rethrow_gui_failure() {
  try {
    std::rethrow_exception(gui_failure_);
  } catch (const std::exception& e) {
    VP_THROW("the window '" << title_ << "' failed: " << e.what());
  }
}

void WindowView::process(ProcessContext& ctx) {
  bool failed = false;
  {
    std::lock_guard lock(mutex_);
    failed = gui_failure_ != nullptr;
  }
  if (failed) rethrow_gui_failure();  // the GUI thread has ended: nothing writes it any more
  loop_.process(ctx, [this](const cv::Mat& view) {
    cv::Mat copy = view.clone();  // outside the lock: the GUI thread never waits for the copy
    std::lock_guard lock(mutex_);
    pending_ = std::move(copy);
  });
}

void WindowView::stop_gui() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  if (gui_thread_.joinable()) gui_thread_.join();
}

void WindowView::close() {
  if (params_.hold_at_end && gui_thread_.joinable() && open_context_ && !loop_.playback().quit_requested() &&
      !open_context_->stop_requested()) {
    open_context_->log(LogLevel::kInfo, "the stream has ended; the window stays until q, Esc or Ctrl-C");
    loop_.playback().wait_for_quit([this] { return open_context_->stop_requested(); });
  }
  stop_gui();
}

Metrics WindowView::metrics() const {
  Metrics m;
  loop_.add_metrics(m);
  m.values["keys_count"] = static_cast<double>(keys_.load());
  return m;
}

}  // namespace visionpipe::view
