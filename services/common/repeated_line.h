// A log line that may come back every few seconds while a service waits (a request sent again, a
// peer that does not answer): the first is printed, the repeats within `every` are only counted,
// and the next one printed says how many came and over how long, "(24 times in 6 min)", so that
// hours of waiting leave a few lines that still say what happened.
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace arl {

class RepeatedLine {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RepeatedLine(Clock::duration every = std::chrono::minutes(1)) : every_(every) {}

  // Called at each occurrence: what to append to the line if it is printed now ("" the first
  // time), or nothing when it is only counted.
  std::optional<std::string> occur(Clock::time_point now);
  // The condition cleared: the next occurrence is printed at once.
  void reset() { printed_.reset(); }

 private:
  Clock::duration every_;
  std::optional<Clock::time_point> printed_;  // the last occurrence printed
  int since_printed_ = 0;                     // occurrences after it
};

// "40 s", "6 min", "3 h": a wait, as a person reads it.
std::string humanDuration(std::chrono::steady_clock::duration d);

}  // namespace arl
