// libFuzzer target: the experiment config parser and validation (protobuf text format, as
// `arl experiment`, `arl run` and every service read it). Any input must either parse into a
// valid config that the libraries accept, or be refused with ConfigError; nothing may crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "services/wiring/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const arl::pb::ExperimentConfig config = arl::parseConfig(text, "fuzz");
    arl::validateConfig(config);
    const arl::ExperimentOptions options = arl::toExperimentOptions(config);
    const std::unique_ptr<arl::Task> task = arl::makeTask(config.task());
    (void)options;
    (void)arl::parseTaskConfig(arl::taskConfigText(config.task()));
  } catch (const arl::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
