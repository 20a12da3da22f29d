// libFuzzer harness: the nominal file reader ([trajectory] nominal, collocate --from).
#include "fuzz_util.hpp"
#include "swingup/io/nominal_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = swingup::fuzz::write_scratch("nominal.json", data, size);
  swingup::fuzz::bad_input_is_config_error([&] { swingup::read_nominal_file(path); });
  return 0;
}
