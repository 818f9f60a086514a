#pragma once
// Process-wide malloc set-up for the commands that run the whole pipeline on one mesh.

#include <string>

namespace reebtool {

/// Prepares glibc malloc for one large computation in this short-lived process
/// (the CLI owns the process; libraries never call this). Call once, before the
/// mesh is loaded; later calls do nothing. It
/// - keeps freed memory for reuse instead of returning it to the kernel
///   (M_TRIM_THRESHOLD), and serves blocks up to 32 MiB from the heap
///   (M_MMAP_THRESHOLD), so that the pipeline's temporaries of one stage reuse
///   the pages of the previous one instead of faulting in fresh ones;
/// - puts helper threads on the main arena (M_ARENA_MAX = 1);
/// - grows the heap once by 16 MiB + 16 x the size of `input` (capped at 2 GiB
///   of address space, none of it touched here) and advises that range
///   MADV_HUGEPAGE, so that first touches fault 2 MiB pages instead of 4 KiB;
///   glibc writes nothing into that range before the advice, and the blocks
///   allocated afterwards start on a 2 MiB boundary (one block below it is
///   kept unused), so no 2 MiB region of the range falls back to 4 KiB pages.
/// Without glibc or Linux it does nothing. Never throws.
void prepare_heap(const std::string& input);

}  // namespace reebtool
