/* fuzz_decoder.cpp: libFuzzer target for the firmware's byte-at-a-time FrameDecoder
 * (arduino/micromouse/frame_codec.cpp), built with AddressSanitizer and UBSan (fuzz/Makefile).
 *
 * The input is a byte stream from the host. Every result the decoder reports must match
 * wire_check.h's reading of the spec for the same frame (same outcome; for a good frame the
 * same raw bytes as far as the decoder keeps them), a good frame must encode back to the bytes it
 * came from (frame_encode), and
 * the decoder's counters must add up. Any difference aborts with the bytes of the frame. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <vector>

#include "frame_codec.h"
#include "wire_check.h"

static FrameDecoder decoder;
/* FUZZ_SELFTEST=1: the spec's answer for a good frame is taken as BAD_CRC, so the oracle must fail
 * at the first good frame (the test that proves it can). */
static const bool selftest = getenv("FUZZ_SELFTEST") != 0;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  decoder.reset();
  decoder.frames_ok = 0;
  decoder.frames_bad = 0;
  decoder.bytes_dropped = 0;
  std::vector<uint8_t> raw, encoded;
  size_t frame_start = 0;
  bool oversize_reported = false;
  uint32_t ok = 0, bad = 0;
  for (size_t i = 0; i < size; i++) {
    uint8_t result = decoder.feed(data[i]);
    if (data[i] != 0) {
      if (result == FRAME_OVERSIZE) {
        if (oversize_reported) wire::fail("oversize reported twice for one frame", data + frame_start, i + 1 - frame_start);
        oversize_reported = true;
        bad++;
      } else if (result != FRAME_NONE) {
        wire::fail("a result before the delimiter", data + frame_start, i + 1 - frame_start);
      }
      continue;
    }
    const uint8_t *frame = data + frame_start;
    size_t length = i - frame_start;
    frame_start = i + 1;
    bool was_oversize = oversize_reported;
    oversize_reported = false;
    if (length == 0) {
      if (result != FRAME_NONE) wire::fail("a result for an empty frame", frame, length);
      continue;
    }
    wire::Outcome expected = wire::classify(frame, length, &raw);
    if (selftest && expected == wire::OK) expected = wire::BAD_CRC;
    if (was_oversize) {
      if (expected != wire::OVERSIZE) wire::fail("firmware said oversize, the spec does not", frame, length);
      if (result != FRAME_NONE) wire::fail("a second result after oversize", frame, length);
      continue;
    }
    if (result != (uint8_t)expected) {
      fprintf(stderr, "firmware result %u, spec %u\n", result, (unsigned)expected);
      wire::fail("firmware and spec disagree", frame, length);
    }
    if (result == FRAME_OK) {
      ok++;
      /* the decoder keeps a frame's first DECODER_KEPT_BYTES (a request's longest) and counts
       * the whole length: compare what it kept */
      size_t kept = raw.size() < DECODER_KEPT_BYTES ? raw.size() : DECODER_KEPT_BYTES;
      if (decoder.length != raw.size() || memcmp(decoder.raw, raw.data(), kept) != 0)
        wire::fail("good frame decoded to other bytes", frame, length);
      uint8_t buffer[FRAME_BUFFER_BYTES], wire_bytes[FRAME_WIRE_BYTES];
      memcpy(buffer, raw.data(), raw.size());
      uint8_t n = frame_encode(buffer, raw[0], raw[1], (uint8_t)(raw.size() - 4), wire_bytes);
      if (n != length + 2 || memcmp(wire_bytes + 1, frame, length) != 0)
        wire::fail("good frame does not encode back to its bytes", frame, length);
    } else {
      bad++;
    }
  }
  if (decoder.frames_ok != ok || decoder.frames_bad != (uint16_t)bad)
    wire::fail("decoder counters do not add up", data, size);
  return 0;
}
