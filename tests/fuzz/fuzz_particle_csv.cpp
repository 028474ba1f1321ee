// libFuzzer target: the particle CSV reader and the checks `demix validate`
// makes on particles from a file (box, walls, overlaps, masses). The first
// byte picks the walls (a bit per face), the rest is the file. Bad input must
// end in an InputError; anything else is a bug.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "demix/core/error.hpp"
#include "demix/scenario/setup.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The file through a memory file descriptor: the reader opens a path.
  const int fd = memfd_create("particles.csv", 0);
  if (fd < 0) return 0;
  std::size_t done = 1;
  while (done < size) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n <= 0) break;
    done += std::size_t(n);
  }
  demix::Scenario sc;
  sc.file = "fuzz.toml";
  sc.particles.file = "/proc/self/fd/" + std::to_string(fd);
  sc.domain.size = {0.1, 0.2, 0.1};
  for (int f = 0; f < 6; ++f)
    sc.domain.walls[std::size_t(f)] = (data[0] >> f) & 1;
  sc.contact.settings<demix::contact::PaperLaw>().restitution = 0.5;
  try {
    const demix::Particles p = demix::make_particles(sc);
    demix::derive(sc, p);
  } catch (const demix::InputError&) {
  }
  close(fd);
  return 0;
}
