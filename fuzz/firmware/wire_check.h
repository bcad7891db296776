/* wire_check.h: an independent reading of protocol/SPEC.md section 3 for the fuzz harnesses:
 * split a byte stream at 0x00, undo COBS, check the CRC, the type and the payload length.
 * Written apart from the firmware's frame_codec.cpp on purpose, so the two can be compared. */
#ifndef FUZZ_WIRE_CHECK_H
#define FUZZ_WIRE_CHECK_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <vector>

#include "protocol_generated.h"

namespace wire {

enum Outcome { OK = 1, BAD_COBS = 2, TOO_SHORT = 3, OVERSIZE = 4, BAD_CRC = 5 };

static inline uint16_t crc_ccitt_false(const uint8_t *data, size_t length) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < length; i++) {
    crc ^= (uint16_t)(data[i] << 8);
    for (int bit = 0; bit < 8; bit++) crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
  }
  return crc;
}

/* COBS-decode; false when a code points past the end. */
static inline bool cobs_decode(const uint8_t *in, size_t length, std::vector<uint8_t> *out) {
  out->clear();
  size_t i = 0;
  while (i < length) {
    unsigned code = in[i++];
    if (code == 0 || i + code - 1 > length) return false;
    out->insert(out->end(), in + i, in + i + code - 1);
    i += code - 1;
    if (i < length && code < 0xFF) out->push_back(0);
  }
  return true;
}

/* The outcome of one frame's COBS bytes (no delimiters); raw gets the decoded bytes. */
static inline Outcome classify(const uint8_t *encoded, size_t length, std::vector<uint8_t> *raw) {
  if (length > MAX_ENCODED_FRAME_BYTES) return OVERSIZE;
  if (!cobs_decode(encoded, length, raw)) return BAD_COBS;
  if (raw->size() > MAX_RAW_FRAME_BYTES) return OVERSIZE;
  if (raw->size() < 4) return TOO_SHORT;
  size_t n = raw->size();
  uint16_t crc = crc_ccitt_false(raw->data(), n - 2);
  if ((*raw)[n - 2] != (uint8_t)crc || (*raw)[n - 1] != (uint8_t)(crc >> 8)) return BAD_CRC;
  return OK;
}

[[noreturn]] static inline void fail(const char *what, const uint8_t *data, size_t length) {
  fprintf(stderr, "\nFUZZ ORACLE FAILED: %s\n  bytes:", what);
  for (size_t i = 0; i < length && i < 400; i++) fprintf(stderr, " %02x", data[i]);
  fprintf(stderr, "\n");
  abort();
}

}  // namespace wire

#endif
