// libFuzzer harness: what a resume and `merge` read back. The first line is a shard's
// manifest.json, the rest its trials.jsonl; a manifest and rows that pass the checks
// are summarised as the merge would.
#include <algorithm>

#include "fuzz_util.hpp"
#include "sweep_files.hpp"
#include "sweep_summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* nl = std::find(data, data + size, static_cast<std::uint8_t>('\n'));
  const std::size_t head = static_cast<std::size_t>(nl - data);
  const std::string rows_path =
      swingup::fuzz::write_scratch("trials.jsonl", nl == data + size ? nl : nl + 1, nl == data + size ? 0 : size - head - 1);
  swingup::fuzz::bad_input_is_config_error([&] {
    const nlohmann::json m = swingup::parse_json(std::string(reinterpret_cast<const char*>(data), head), "manifest.json");
    swingup::mc::check_manifest(m, "manifest.json");
    const swingup::JsonLines rows = swingup::mc::read_rows(rows_path, swingup::TornTail::Refuse);
    swingup::mc::summarise(m, rows.rows);
  });
  return 0;
}
