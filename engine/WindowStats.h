// The running statistics an observable keeps over its averaging windows, by name: one reset
// for all when a window opens, and saved and restored by name in checkpoints (engine/Lifecycle.h).
// Declare it before the references into it:
//   WindowStats stats_{"mean", "bottom"};
//   RunningStats &mean_ = stats_["mean"], &bottom_ = stats_["bottom"];
#pragma once

#include <deque>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/Analysis.h"
#include "engine/Params.h"

namespace dysmal {

class WindowStats {
 public:
  WindowStats(std::initializer_list<const char*> names) {
    for (const char* n : names) stats_.emplace_back(n, RunningStats{});
  }
  WindowStats(const WindowStats&) = delete;  // the references into it must stay valid
  WindowStats& operator=(const WindowStats&) = delete;

  RunningStats& operator[](const std::string& name) {
    for (auto& [n, s] : stats_)
      if (n == name) return s;
    throw std::logic_error("WindowStats: no statistic named " + name);
  }
  void reset() {
    for (auto& entry : stats_) entry.second.reset();
  }
  // {"name": [count, mean, m2], ...}
  json save() const {
    json j = json::object();
    for (const auto& [n, s] : stats_) j[n] = s.save();
    return j;
  }
  // From save()'s object: every name must be there (a checkpoint of another observable or
  // version is refused, naming the one missing).
  void restore(const json& j) {
    for (auto& [n, s] : stats_) {
      if (!j.contains(n))
        throw std::runtime_error("the saved window statistics have no \"" + n + "\"");
      s.restore(j.at(n));
    }
  }
  // From checkpoint format 1, where they were saved in a list by position: `first` is the
  // list's index of the first statistic, in the order of construction; statistics past the end
  // of the list (added after that checkpoint was written) stay reset.
  void restore_positional(const json& list, std::size_t first = 0) {
    for (std::size_t k = 0; k < stats_.size() && first + k < list.size(); ++k)
      stats_[k].second.restore(list[first + k]);
  }

 private:
  std::deque<std::pair<std::string, RunningStats>> stats_;  // a deque: references stay valid
};

}  // namespace dysmal
