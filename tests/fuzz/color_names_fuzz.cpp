// Fuzzes the Colour Names table reader (csv, plain and rgb forms): text -> a 32768-row table, or a
// visionpipe::Error naming file:line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "color_names_table.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)visionpipe::hogcn::ColorNamesTable::parse(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz_w2c.txt");
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
