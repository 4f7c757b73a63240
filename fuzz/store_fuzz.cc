// libFuzzer target: the experiment store reader. The input is written as the store file (a
// damaged or hostile SQLite file, or a valid one with garbage records); opening it and reading
// every table the way a restarted service and `arl export` / `arl replay` do must either work
// or throw StoreError, never crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "services/store/experiment_store.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = "/tmp/arl-store-fuzz-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = arl::store::storeFile(dir);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(file + suffix);
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    arl::store::StoreOptions existing;
    existing.existing = true;
    existing.busy_ms = 0;
    arl::store::ExperimentStore s(file, existing);
    (void)s.experiment();
    (void)s.requests();
    (void)s.episodes();
    (void)s.queries();
    (void)s.maxQueryId();
    (void)s.ratings();
    (void)s.replies();
    (void)s.results();
    (void)s.checkpoints();
  } catch (const arl::store::StoreError&) {
  }
  return 0;
}
