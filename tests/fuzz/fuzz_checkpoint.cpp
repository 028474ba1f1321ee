// libFuzzer target: the checkpoint decoder and the structure checks of
// restore_simulation. The input is a checkpoint's payload; the target puts a
// valid header (magic, version, length, checksum) in front, so that the
// fuzzer explores the sections rather than the checksum. A decoded state is
// applied to a small simulation (the structure checks: every index and
// length; the values themselves are trusted once the checksum matched).
// Anything but an InputError is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "demix/core/error.hpp"
#include "demix/io/binary.hpp"
#include "demix/run/checkpoint.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace {

const char* kScenario = R"(
[domain]
size = [0.05, 0.1, 0.05]
[particles]
count = 8
radius = { min = 0.004, max = 0.006 }
[[body]]
rectangles = [ { origin = [0.01, 0.0, 0.0], u = [0.0, 0.01, 0.0], v = [0.0, 0.0, 0.05] } ]
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const demix::Scenario sc = demix::read_scenario_string(kScenario, "fuzz.toml", "/");
  const std::string_view payload(reinterpret_cast<const char*>(data), size);
  std::string file = "DEMIXCKP";
  demix::ByteWriter h;
  h.put(demix::kCheckpointVersion);
  h.put(std::uint32_t(0x01020304));
  h.put(std::uint64_t(size));
  h.put(demix::fnv1a64(payload));
  file += h.bytes();
  file += payload;
  try {
    demix::Checkpoint c = demix::decode_checkpoint(file, "fuzz.bin");
    const demix::Particles p = demix::make_particles(sc);
    const demix::Derived d = demix::derive(sc, p);
    demix::Simulation sim(p, demix::make_walls(sc), demix::make_config(sc, d));
    demix::restore_simulation(sim, std::move(c.simulation), "fuzz.bin");
  } catch (const demix::InputError&) {
  }
  return 0;
}
