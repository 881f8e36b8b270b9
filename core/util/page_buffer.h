// Large, short-lived byte buffers (a file read whole, an inflated payload) backed by their own
// pages. On a virtual machine a first touch of each 4 KiB page is a trap that costs far more than
// filling it: 12 MB faulted page by page took 120-130 ms here, against ~25 ms with huge pages.
// The buffer asks for transparent huge pages where the kernel allows them; contents start undefined.
#pragma once
#include <cstddef>
#include <memory>

namespace mar {

// n bytes (n may be 0); nullptr only when the memory cannot be had.
std::shared_ptr<char[]> allocatePageBuffer(size_t n);

}  // namespace mar
