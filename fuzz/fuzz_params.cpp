// libFuzzer harness: the params file reader (evaluate --params, simulate --params).
#include "fuzz_util.hpp"
#include "swingup/io/params_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = swingup::fuzz::write_scratch("params.json", data, size);
  swingup::fuzz::bad_input_is_config_error([&] { swingup::load_params_file(path); });
  return 0;
}
