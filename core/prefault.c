/* Memory advice for large blocks written in full: transparent huge pages on the 2 MiB-aligned part and one
 * prefault call (Linux MADV_HUGEPAGE, MADV_POPULATE_WRITE), so that the first touch does not cost one page
 * fault per 4 KiB (several microseconds each on a VM). Advisory: errors ignored, a no-op elsewhere and below
 * 2 MiB. Used by fem/ (matrix arrays, factor value maps) and modal/ (Lanczos basis, result shapes).
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _DEFAULT_SOURCE /* madvise */
#include <stdint.h>
#include <sys/mman.h>

#include "core/ab_core.h"

void ab_prefault(void *p, size_t bytes) {
#if defined(MADV_HUGEPAGE) || defined(MADV_POPULATE_WRITE)
  const uintptr_t huge = (uintptr_t)2 << 20, page = 4096;
  uintptr_t a, e;
  if (!p || bytes < huge) return;
#ifdef MADV_HUGEPAGE
  a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
  e = ((uintptr_t)p + bytes) & ~(huge - 1);
  if (e > a) (void)madvise((void *)a, (size_t)(e - a), MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE
  a = ((uintptr_t)p + page - 1) & ~(page - 1);
  e = ((uintptr_t)p + bytes) & ~(page - 1);
  if (e > a) (void)madvise((void *)a, (size_t)(e - a), MADV_POPULATE_WRITE);
#endif
#else
  (void)p;
  (void)bytes;
#endif
}
