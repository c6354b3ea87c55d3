/* Structural check of a MAT v5 file before libmatio reads it.
 *
 * libmatio trusts the counts a file declares: the dimensions of a variable, the number of struct fields and
 * cell elements, the sizes of the data behind them. A corrupt file can therefore make it allocate absurd
 * amounts (Mat_VarReadInfo on a struct) or hand out data buffers shorter than the dimensions say (over-reads
 * by the caller). This walk checks, from the bytes alone, that every element of the file is self-consistent
 * before libmatio is given the file:
 *   - the 128-byte header (MAT v5 version 0x0100, endian indicator "IM" or "MI");
 *   - every top-level element is an uncompressed miMATRIX whose tag fits in the file;
 *   - inside each miMATRIX: array flags (miUINT32, 8 bytes), dimensions (miINT32, rank 2..32, no negative
 *     entry), name (miINT8, normal or small-element form), then per class:
 *       numeric: real (and, if complex, imaginary) part of a numeric type, byte count exactly
 *                prod(dims) x element size;
 *       char:    one data element, 8/16-bit codes exactly prod(dims) x unit bytes (UTF-8: prod .. 4 prod);
 *       cell:    exactly prod(dims) miMATRIX subelements;
 *       struct:  field-name length 1..64, names (miINT8) an exact multiple of it, each NUL-terminated,
 *                then exactly prod(dims) x nfields miMATRIX subelements;
 *     and the subelements (each padded to 8 bytes) fill the miMATRIX exactly;
 *   - nesting at most 16 deep.
 * Reference: "MATLAB 7 MAT-File Format", The MathWorks, 2024 (Chapter 1: data element tags, small data
 * element format, miMATRIX subelements per array class).
 * Compressed variables (miCOMPRESSED, MATLAB's default `save`, -v7) are inflated here with zlib (bounded:
 * at most MAT5_MAX_INFLATE bytes) and their content checked the same way: it must be exactly one miMATRIX.
 * aeroblade writes uncompressed files (docs/export-format.md), but an export re-saved by MATLAB loads.
 * Sparse, object, function and opaque classes are refused: an aeroblade export has none, and libmatio's
 * readers of them trust further counts.
 * SPDX-License-Identifier: GPL-2.0-or-later */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "export/export_impl.h"

enum {
  MI_INT8 = 1,
  MI_UINT8 = 2,
  MI_INT16 = 3,
  MI_UINT16 = 4,
  MI_INT32 = 5,
  MI_UINT32 = 6,
  MI_SINGLE = 7,
  MI_DOUBLE = 9,
  MI_INT64 = 12,
  MI_UINT64 = 13,
  MI_MATRIX = 14,
  MI_COMPRESSED = 15,
  MI_UTF8 = 16,
  MI_UTF16 = 17,
  MI_UTF32 = 18
};
enum { MX_CELL = 1, MX_STRUCT = 2, MX_OBJECT = 3, MX_CHAR = 4, MX_SPARSE = 5, MX_DOUBLE = 6, MX_UINT64 = 15 };

#define MAT5_MAX_DEPTH 16
#define MAT5_MAX_RANK 32
#define MAT5_MAX_FILE ((size_t)1 << 31)    /* 2 GiB: far beyond any blade export */
#define MAT5_MAX_INFLATE ((size_t)1 << 30) /* 1 GiB: one inflated variable */

typedef struct walk {
  ab_ctx *ctx;
  const char *path;
  const unsigned char *b;
  size_t n;
  size_t top_n; /* size of the file (a compressed variable's walk has n = its inflated size) */
  size_t zoff;  /* > 0: walking the inflated data of the compressed variable at this byte of the file */
  int swap;
  char var[192]; /* "item 'name'" (or "top-level item N" before its name is read), for messages */
} walk;

static uint32_t u32(const walk *w, size_t off) {
  const unsigned char *p = w->b + off;
  return w->swap ? (uint32_t)p[3] | (uint32_t)p[2] << 8 | (uint32_t)p[1] << 16 | (uint32_t)p[0] << 24
                 : (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* Bytes per element of a numeric storage type (0: not numeric). */
static size_t mi_size(uint32_t t) {
  switch (t) {
    case MI_INT8:
    case MI_UINT8:
      return 1;
    case MI_INT16:
    case MI_UINT16:
      return 2;
    case MI_INT32:
    case MI_UINT32:
    case MI_SINGLE:
      return 4;
    case MI_DOUBLE:
    case MI_INT64:
    case MI_UINT64:
      return 8;
    default:
      return 0;
  }
}

/* One data element at off inside [off, end): its type, payload offset and byte count, and the offset after it
 * (8-byte padded; the small form takes 8 bytes in all). */
typedef struct elem {
  uint32_t type;
  size_t data, nbytes, next;
} elem;

static ab_status tag(walk *w, size_t off, size_t end, const char *what, elem *el) {
  ab_ctx *ctx = w->ctx;
  ab_status st = AB_OK;
  AB_CHECK(end >= off && end - off >= 8, AB_E_INPUT, "%s: corrupt MAT file: %s of %s missing at byte %zu (truncated?)",
           w->path, what, w->var, off);
  const uint32_t w0 = u32(w, off);
  if (w0 >> 16) { /* small data element: type and size in one word, payload in the next four bytes */
    el->type = w0 & 0xffffu;
    el->nbytes = w0 >> 16;
    el->data = off + 4;
    el->next = off + 8;
    AB_CHECK(el->nbytes <= 4, AB_E_INPUT,
             "%s: corrupt MAT file: %s of %s at byte %zu: small element of %zu bytes (at most 4)", w->path, what,
             w->var, off, el->nbytes);
    goto cleanup;
  }
  el->type = w0;
  el->nbytes = u32(w, off + 4);
  el->data = off + 8;
  const size_t room = end - off - 8, padded = (el->nbytes + 7u) & ~(size_t)7u;
  AB_CHECK(el->nbytes <= room, AB_E_INPUT,
           "%s: corrupt MAT file: %s of %s at byte %zu: %zu bytes declared, only %zu remain (truncated?)", w->path,
           what, w->var, off, el->nbytes, room);
  /* the last element of an enclosing one may omit its padding only if nothing follows */
  el->next = padded <= room ? off + 8 + padded : end;
cleanup:
  return st;
}

static ab_status matrix(walk *w, size_t off, size_t end, int depth, elem *out);

/* The contents of an miMATRIX payload [p, end). */
static ab_status matrix_body(walk *w, size_t p, size_t end, int depth) {
  ab_ctx *ctx = w->ctx;
  ab_status st = AB_OK;
  elem fl = {0}, dm = {0}, nm = {0}, el = {0}; /* zeroed: GCC -O3 cannot see that tag() sets them on AB_OK */
  AB_TRY(tag(w, p, end, "array flags", &fl));
  AB_CHECK(fl.type == MI_UINT32 && fl.nbytes == 8, AB_E_INPUT,
           "%s: corrupt MAT file: array flags of %s at byte %zu: expected 8 bytes of miUINT32", w->path, w->var, p);
  const uint32_t flags = u32(w, fl.data), cls = flags & 0xffu;
  const int complex_ = (flags & 0x0800u) != 0;
  AB_TRY(tag(w, fl.next, end, "dimensions", &dm));
  AB_CHECK(dm.type == MI_INT32 && dm.nbytes % 4 == 0 && dm.nbytes >= 8 && dm.nbytes <= 4 * MAT5_MAX_RANK, AB_E_INPUT,
           "%s: corrupt MAT file: dimensions of %s at byte %zu: expected 2..%d miINT32 values", w->path, w->var,
           fl.next, MAT5_MAX_RANK);
  AB_TRY(tag(w, dm.next, end, "array name", &nm));
  AB_CHECK(nm.type == MI_INT8 && nm.nbytes <= 4096, AB_E_INPUT,
           "%s: corrupt MAT file: array name of %s at byte %zu: expected miINT8 text", w->path, w->var, dm.next);
  if (depth == 0) {
    char name[64];
    const size_t len = nm.nbytes < sizeof name - 1 ? nm.nbytes : sizeof name - 1;
    memcpy(name, w->b + nm.data, len);
    name[len] = '\0';
    for (size_t k = 0; k < len; k++)
      if (name[k] < 32 || name[k] > 126) name[k] = '?';
    if (w->zoff)
      snprintf(w->var, sizeof w->var, "item '%s' (compressed at byte %zu; offsets in its inflated data)", name,
               w->zoff);
    else
      snprintf(w->var, sizeof w->var, "item '%s'", name);
  }
  size_t count = 1;
  for (size_t k = 0; k < dm.nbytes / 4; k++) {
    const uint32_t d = u32(w, dm.data + 4 * k);
    AB_CHECK(d <= INT32_MAX, AB_E_INPUT, "%s: corrupt MAT file: %s has a negative dimension", w->path, w->var);
    /* no valid element count exceeds the file's size in bytes (numeric data and subelements take >= 1 byte each;
     * an empty dimension makes the count 0 whatever the others say) */
    if (d == 0) {
      count = 0;
    } else if (count) {
      AB_CHECK(count <= w->n / d, AB_E_INPUT,
               "%s: corrupt MAT file: %s declares more elements than the file (%zu bytes) can hold", w->path, w->var,
               w->n);
      count *= d;
    }
  }
  size_t q = nm.next;
  if (cls == MX_CELL || cls == MX_STRUCT) {
    size_t nf = 1;
    if (cls == MX_STRUCT) {
      elem fn, names;
      AB_TRY(tag(w, q, end, "field-name length", &fn));
      AB_CHECK(fn.type == MI_INT32 && fn.nbytes == 4, AB_E_INPUT,
               "%s: corrupt MAT file: field-name length of struct %s at byte %zu: expected one miINT32", w->path,
               w->var, q);
      const uint32_t len = u32(w, fn.data);
      AB_CHECK(len >= 1 && len <= 64, AB_E_INPUT,
               "%s: corrupt MAT file: struct %s declares field names of %u bytes (expected 1..64)", w->path, w->var,
               (unsigned)len);
      AB_TRY(tag(w, fn.next, end, "field names", &names));
      AB_CHECK(names.type == MI_INT8 && names.nbytes % len == 0, AB_E_INPUT,
               "%s: corrupt MAT file: field names of struct %s at byte %zu: expected miINT8, a multiple of %u bytes",
               w->path, w->var, fn.next, (unsigned)len);
      nf = names.nbytes / len;
      for (size_t k = 0; k < nf; k++)
        AB_CHECK(memchr(w->b + names.data + k * len, 0, len) != NULL, AB_E_INPUT,
                 "%s: corrupt MAT file: field name %zu of struct %s is not terminated", w->path, k + 1, w->var);
      q = names.next;
    }
    AB_CHECK(nf == 0 || count <= w->n / nf, AB_E_INPUT,
             "%s: corrupt MAT file: %s declares more elements than the file can hold", w->path, w->var);
    AB_CHECK(depth < MAT5_MAX_DEPTH, AB_E_INPUT, "%s: corrupt MAT file: %s is nested more than %d levels deep", w->path,
             w->var, MAT5_MAX_DEPTH);
    for (size_t k = 0; k < count * nf; k++) {
      AB_TRY(matrix(w, q, end, depth + 1, &el));
      q = el.next;
    }
  } else if (cls == MX_CHAR) {
    AB_TRY(tag(w, q, end, "character data", &el));
    const size_t unit = el.type == MI_UTF8 ? 1 : mi_size(el.type);
    const int ok = (el.type == MI_UTF8 || el.type == MI_UTF16 || el.type == MI_UTF32 || el.type == MI_UINT8 ||
                    el.type == MI_INT8 || el.type == MI_UINT16 || el.type == MI_INT16) &&
                   (el.type == MI_UTF8    ? el.nbytes >= count && el.nbytes / 4 <= count
                    : el.type == MI_UTF16 ? el.nbytes == 2 * count
                    : el.type == MI_UTF32 ? el.nbytes == 4 * count
                                          : el.nbytes == unit * count);
    AB_CHECK(ok, AB_E_INPUT,
             "%s: corrupt MAT file: character data of %s at byte %zu: %zu bytes of type %u for %zu characters", w->path,
             w->var, q, el.nbytes, (unsigned)el.type, count);
    q = el.next;
  } else if (cls >= MX_DOUBLE && cls <= MX_UINT64) {
    for (int part = 0; part < 1 + complex_; part++) {
      AB_TRY(tag(w, q, end, part ? "imaginary part" : "real part", &el));
      const size_t sz = mi_size(el.type);
      AB_CHECK(sz && el.nbytes == sz * count, AB_E_INPUT,
               "%s: corrupt MAT file: %s of %s at byte %zu: %zu bytes of type %u for %zu elements (expected %zu)",
               w->path, part ? "imaginary part" : "real part", w->var, q, el.nbytes, (unsigned)el.type, count,
               sz * count);
      q = el.next;
    }
  } else {
    AB_CHECK(0, AB_E_INPUT, "%s: MAT variable %s is of array class %u (%s): not part of an aeroblade export", w->path,
             w->var, (unsigned)cls,
             cls == MX_SPARSE   ? "sparse"
             : cls == MX_OBJECT ? "object"
                                : "function, opaque or unknown");
  }
  AB_CHECK(q == end, AB_E_INPUT, "%s: corrupt MAT file: %s: %zu bytes left over inside the variable at byte %zu",
           w->path, w->var, end > q ? end - q : (size_t)0, q);
cleanup:
  return st;
}

static ab_status matrix(walk *w, size_t off, size_t end, int depth, elem *out);

/* A top-level miCOMPRESSED element: its zlib stream inflated (bounded) must hold exactly one miMATRIX, checked
 * like an uncompressed one (counts bounded by the inflated size). */
static ab_status compressed(walk *w, size_t off, const elem *el) {
  ab_status st = AB_OK;
  ab_ctx *ctx = w->ctx;
  unsigned char *buf = NULL;
  size_t cap = 4 * el->nbytes + 4096, n = 0;
  int zinit = 0, zrc = Z_OK;
  z_stream zs;
  memset(&zs, 0, sizeof zs);
  AB_CHECK(el->nbytes <= UINT32_MAX, AB_E_INPUT, "%s: compressed MAT variable at byte %zu is too large", w->path, off);
  AB_CHECK(inflateInit(&zs) == Z_OK, AB_E_NOMEM, "out of memory (zlib)");
  zinit = 1;
  zs.next_in = (unsigned char *)(w->b + el->data);
  zs.avail_in = (uInt)el->nbytes;
  buf = ab_malloc(ctx, cap);
  AB_CHECK(buf, AB_E_NOMEM, "out of memory");
  while (zrc != Z_STREAM_END) {
    if (n == cap) {
      AB_CHECK(cap < MAT5_MAX_INFLATE, AB_E_INPUT,
               "%s: corrupt MAT file: the compressed variable at byte %zu inflates to more than %zu bytes", w->path,
               off, (size_t)MAT5_MAX_INFLATE);
      cap = cap * 2 < MAT5_MAX_INFLATE ? cap * 2 : MAT5_MAX_INFLATE;
      unsigned char *nb = ab_realloc(ctx, buf, cap);
      AB_CHECK(nb, AB_E_NOMEM, "out of memory");
      buf = nb;
    }
    zs.next_out = buf + n;
    zs.avail_out = (uInt)(cap - n);
    zrc = inflate(&zs, Z_NO_FLUSH);
    n = cap - zs.avail_out;
    AB_CHECK(zrc == Z_OK || zrc == Z_STREAM_END || (zrc == Z_BUF_ERROR && n == cap), AB_E_INPUT,
             "%s: corrupt MAT file: the compressed variable at byte %zu does not inflate (zlib: %s)", w->path, off,
             zrc == Z_BUF_ERROR ? "truncated stream"
             : zs.msg           ? zs.msg
                                : "error");
  }
  {
    walk iw = *w;
    elem m;
    iw.b = buf;
    iw.n = n;
    iw.zoff = off;
    snprintf(iw.var, sizeof iw.var, "the compressed item at byte %zu (offsets in its inflated data)", off);
    AB_TRY(matrix(&iw, 0, n, 0, &m));
    AB_CHECK(
        m.next >= n, AB_E_INPUT,
        "%s: corrupt MAT file: the compressed variable at byte %zu holds more than one item (%zu of %zu bytes used)",
        w->path, off, m.next, n);
  }
cleanup:
  if (zinit) inflateEnd(&zs);
  ab_free(buf);
  return st;
}

/* One miMATRIX element at off (empty ones, 0 bytes, are allowed below the top level). */
static ab_status matrix(walk *w, size_t off, size_t end, int depth, elem *out) {
  ab_status st = AB_OK;
  ab_ctx *ctx = w->ctx;
  AB_TRY(tag(w, off, end, depth ? "a struct field or cell element" : "the tag", out));
  if (depth == 0 && out->type == MI_COMPRESSED && w->n == w->top_n) {
    out->next = out->data + out->nbytes; /* compressed elements are not padded to 8 bytes */
    AB_TRY(compressed(w, off, out));
    goto cleanup;
  }
  AB_CHECK(out->type == MI_MATRIX && out->data + out->nbytes <= end, AB_E_INPUT,
           "%s: corrupt MAT file: %s at byte %zu is of data type %u, expected miMATRIX (14)", w->path,
           depth ? "a struct field or cell element" : "a top-level item", off, (unsigned)out->type);
  AB_CHECK(out->nbytes > 0 || depth > 0, AB_E_INPUT, "%s: corrupt MAT file: empty top-level item at byte %zu", w->path,
           off);
  if (out->nbytes > 0) AB_TRY(matrix_body(w, out->data, out->data + out->nbytes, depth));
cleanup:
  return st;
}

ab_status ab_export_mat5_check_buffer(ab_ctx *ctx, const char *path, const unsigned char *b, size_t n) {
  ab_status st = AB_OK;
  walk w = {ctx, path, b, n, n, 0, 0, ""};
  AB_CHECK(n >= 128, AB_E_INPUT, "%s: not a MAT file: %zu bytes, shorter than the 128-byte MAT header (truncated?)",
           path, n);
  const uint16_t host = 1;
  const int little = *(const unsigned char *)&host == 1;
  if (b[126] == 'I' && b[127] == 'M')
    w.swap = !little;
  else if (b[126] == 'M' && b[127] == 'I')
    w.swap = little;
  else
    AB_CHECK(0, AB_E_INPUT, "%s: not a MAT v5 file (no endian indicator at bytes 126-127)", path);
  {
    const unsigned v = w.swap ? (unsigned)b[124] << 8 | b[125] : (unsigned)b[125] << 8 | b[124];
    AB_CHECK(v != 0x0200, AB_E_INPUT,
             "%s: a MAT v7.3 (HDF5) file: aeroblade reads MAT v5 files (from MATLAB: save -v6)", path);
    AB_CHECK(v == 0x0100, AB_E_INPUT, "%s: not a MAT v5 file (version 0x%04x at bytes 124-125, expected 0x0100)", path,
             v);
  }
  for (size_t off = 128, k = 1; off < n; k++) {
    elem el;
    snprintf(w.var, sizeof w.var, "top-level item %zu", k);
    AB_TRY(matrix(&w, off, n, 0, &el));
    off = el.next;
  }
cleanup:
  return st;
}

ab_status ab_export_mat5_check(ab_ctx *ctx, const char *path) {
  ab_status st = AB_OK;
  FILE *f = NULL;
  unsigned char *b = NULL;
  struct stat sb;
  AB_CHECK(stat(path, &sb) == 0 && S_ISREG(sb.st_mode), AB_E_IO,
           "%s: cannot read the export file (missing or not a regular file)", path);
  const size_t n = (size_t)sb.st_size;
  AB_CHECK(n <= MAT5_MAX_FILE, AB_E_INPUT, "%s: %zu bytes: too large for a blade export (corrupt?)", path, n);
  f = fopen(path, "rb");
  AB_CHECK(f, AB_E_IO, "%s: cannot open the export file", path);
  AB_ALLOC(b, n + 1);
  AB_CHECK(fread(b, 1, n, f) == n, AB_E_IO, "%s: cannot read the export file (short read)", path);
  AB_TRY(ab_export_mat5_check_buffer(ctx, path, b, n));
cleanup:
  ab_free(b);
  if (f) fclose(f);
  return st;
}
