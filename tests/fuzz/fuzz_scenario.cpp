// libFuzzer target: the scenario reader, and for small scenarios the set-up
// that `demix validate` runs (placement, derived values). Bad input must end
// in an InputError; any other exception, a crash or a sanitizer report is a
// bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "demix/core/error.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const demix::Scenario sc = demix::read_scenario_string(text, "fuzz.toml", "/nonexistent");
    // Placement and derivation too, when cheap: a few particles, no file.
    if (sc.particles.file.empty() && sc.particles.count <= 50) {
      demix::prepare(sc);
    }
  } catch (const demix::InputError&) {
  }
  return 0;
}
