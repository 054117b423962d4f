// Transparent huge pages for large arrays: an accelerator's nodes and leaves and its builder's
// references, a scene file's text, a mesh's numbers as they are read. A buffer of many
// megabytes otherwise takes one page fault per 4 KiB the first time it is written, and rays
// that roam over it miss the TLB; backed by 2 MiB pages it takes 512 times fewer of both.
#pragma once
#include <cstddef>

namespace tray {

// Asks the kernel to back the 2 MiB-aligned part of [data, data + bytes) with huge pages,
// before anything is written there. Only a request: without Linux's transparent huge pages
// (or in their "never" mode) nothing changes, and small buffers are left alone.
void advise_huge_pages(const void* data, size_t bytes);

}  // namespace tray
