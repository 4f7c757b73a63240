#include "services/common/repeated_line.h"

namespace arl {

std::optional<std::string> RepeatedLine::occur(Clock::time_point now) {
  if (!printed_) {
    printed_ = now;
    since_printed_ = 0;
    return std::string();
  }
  ++since_printed_;
  if (now - *printed_ < every_) return std::nullopt;
  const std::string suffix = " (" + std::to_string(since_printed_) +
                             (since_printed_ == 1 ? " time" : " times") + " in " +
                             humanDuration(now - *printed_) + ")";
  printed_ = now;
  since_printed_ = 0;
  return suffix;
}

std::string humanDuration(std::chrono::steady_clock::duration d) {
  const long s = static_cast<long>(std::chrono::duration_cast<std::chrono::seconds>(d).count());
  if (s < 120) return std::to_string(s) + " s";
  if (s < 2 * 3600) return std::to_string((s + 30) / 60) + " min";
  return std::to_string((s + 1800) / 3600) + " h";
}

}  // namespace arl
