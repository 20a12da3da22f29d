// libFuzzer harness: the case config reader (load_config) on arbitrary bytes.
#include "fuzz_util.hpp"
#include "swingup/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = swingup::fuzz::write_scratch("case.toml", data, size);
  swingup::fuzz::bad_input_is_config_error([&] { swingup::load_config(path); });
  return 0;
}
