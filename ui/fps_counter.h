#pragma once
// Frames per second over a sliding window (widget-free, so tests feed it times).
#include <deque>

namespace scs::ui {

class FpsCounter {
 public:
  explicit FpsCounter(double window_s = 1.0) : window_s_(window_s) {}
  void frame(double t_s) {
    times_.push_back(t_s);
    trim(t_s);
  }
  // Frames within the window ending at `now_s`, per second; 0 with no recent frame.
  [[nodiscard]] double fps(double now_s) {
    trim(now_s);
    return static_cast<double>(times_.size()) / window_s_;
  }

 private:
  void trim(double now_s) {
    while (!times_.empty() && times_.front() <= now_s - window_s_) times_.pop_front();
  }
  double window_s_;
  std::deque<double> times_;
};

}  // namespace scs::ui
