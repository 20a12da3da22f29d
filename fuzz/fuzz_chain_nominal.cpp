// libFuzzer harness: the chain nominal reader (swingup plant --nominal) against the
// shipped pendubot-ideal plant file, on arbitrary bytes.
#include "fuzz_util.hpp"
#include "swingup/io/chain_nominal_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const swingup::ChainPlantConfig plant =
      swingup::load_chain_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/plants/pendubot-ideal.toml");
  const std::string path = swingup::fuzz::write_scratch("chain_nominal.json", data, size);
  swingup::fuzz::bad_input_is_config_error(
      [&] { swingup::read_chain_nominal_file<2>(path, plant.name, plant.chain_case); });
  return 0;
}
