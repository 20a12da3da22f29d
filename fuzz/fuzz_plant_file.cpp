// libFuzzer harness: the plant file reader (load_chain_config, docs/plants.md) and the
// model it makes, on arbitrary bytes.
#include "fuzz_util.hpp"
#include "swingup/model/chain_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = swingup::fuzz::write_scratch("plant.toml", data, size);
  swingup::fuzz::bad_input_is_config_error([&] {
    const swingup::ChainPlantConfig cfg = swingup::load_chain_config(path);
    swingup::make_any_plant_model(cfg.params);
  });
  return 0;
}
