// libFuzzer harness: what `report` reads from a sweep directory. The first line is
// summary.json, the rest trials.jsonl.
#include <algorithm>

#include "fuzz_util.hpp"
#include "report_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* nl = std::find(data, data + size, static_cast<std::uint8_t>('\n'));
  const std::size_t head = static_cast<std::size_t>(nl - data);
  swingup::fuzz::write_scratch("summary.json", data, head);
  swingup::fuzz::write_scratch("trials.jsonl", nl == data + size ? nl : nl + 1, nl == data + size ? 0 : size - head - 1);
  swingup::fuzz::bad_input_is_config_error([&] { swingup::report::load_sweep_input(swingup::fuzz::scratch_dir()); });
  return 0;
}
