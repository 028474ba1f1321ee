// Freeing a container's memory. `v = {}` does not: for a std::vector (or a
// string) it assigns an empty initializer list, which clears the elements and
// keeps the capacity. Buffers that are needed only for a while (a rebuild's
// rows, the force pass's slots while the lists are rebuilt) go through this.
#pragma once

#include <utility>

namespace demix {

template <class Container>
void free_memory(Container& c) {
  Container().swap(c);
}

}  // namespace demix
