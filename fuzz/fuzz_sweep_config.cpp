// libFuzzer harness: the sweep config reader (load_sweep_config without the pipelines'
// design), with the shipped case configs beside the input so that valid sweeps reach the
// cell and bound checks.
#include <filesystem>

#include "fuzz_util.hpp"
#include "sweep_config.hpp"

namespace {
void link_cases() {
  static bool done = false;
  if (done) return;
  const std::filesystem::path configs = std::filesystem::path(SWINGUP_SOURCE_DIR) / "configs";
  for (const char* f : {"case1.toml", "case2.toml", "case3.toml", "balance.toml", "robust"})
    std::filesystem::create_symlink(configs / f, std::filesystem::path(swingup::fuzz::scratch_dir()) / f);
  done = true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  link_cases();
  const std::string path = swingup::fuzz::write_scratch("sweep.toml", data, size);
  swingup::fuzz::bad_input_is_config_error([&] { swingup::mc::enumerate_cells(swingup::mc::load_sweep_config(path, false)); });
  return 0;
}
