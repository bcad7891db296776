/* decoder_probe.cpp: the firmware's FrameDecoder (arduino/micromouse/frame_codec.cpp) as a tiny
 * shared library for the Python differential tests (fuzz/firmware_decoder.py loads it). */
#include <stdint.h>
#include <string.h>

#include "frame_codec.h"

/* How many of a frame's first bytes the decoder keeps (the rest is only counted and CRC'd). */
extern "C" __attribute__((visibility("default"))) int probe_kept_bytes() { return DECODER_KEPT_BYTES; }

/* Feed `length` bytes to a fresh decoder. For each result (FRAME_*) in order: results[n] the
 * code, and for FRAME_OK the bytes the decoder kept (at most DECODER_KEPT_BYTES) at
 * raws[n * MAX_RAW_FRAME_BYTES] and the frame's whole decoded length in raw_lengths[n].
 * Returns the number of results (at most capacity). */
extern "C" __attribute__((visibility("default"))) int probe_decode(
    const uint8_t *data, int length, uint8_t *results, uint8_t *raws, uint8_t *raw_lengths,
    int capacity) {
  FrameDecoder decoder;
  decoder.reset();
  decoder.frames_ok = 0;
  decoder.frames_bad = decoder.bytes_dropped = 0;
  int n = 0;
  for (int i = 0; i < length && n < capacity; i++) {
    uint8_t result = decoder.feed(data[i]);
    if (result == FRAME_NONE) continue;
    results[n] = result;
    raw_lengths[n] = 0;
    if (result == FRAME_OK) {
      uint8_t kept = decoder.length < DECODER_KEPT_BYTES ? decoder.length : DECODER_KEPT_BYTES;
      memcpy(raws + n * MAX_RAW_FRAME_BYTES, decoder.raw, kept);
      raw_lengths[n] = decoder.length;
    }
    n++;
  }
  return n;
}
