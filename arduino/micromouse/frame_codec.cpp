/* frame_codec.cpp: see frame_codec.h. */
#include "frame_codec.h"
#include "config.h"
#if defined(__AVR__)
#include <util/crc16.h>
#endif

uint16_t crc16_update(uint16_t crc, uint8_t byte) {
#if defined(__AVR__)
  return _crc_xmodem_update(crc, byte);
#else
  crc ^= (uint16_t)byte << 8;
  for (uint8_t i = 0; i < 8; i++) crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
  return crc;
#endif
}

uint16_t crc16(const uint8_t *data, uint16_t length) {
  uint16_t crc = 0xFFFF;
  for (uint16_t i = 0; i < length; i++) crc = crc16_update(crc, data[i]);
  return crc;
}

uint16_t cobs_encode(const uint8_t *src, uint16_t length, uint8_t *dst) {
  uint16_t code_index = 0, out = 1;
  uint8_t code = 1;
  for (uint16_t i = 0; i < length; i++) {
    if (src[i] == 0) {
      dst[code_index] = code;
      code_index = out++;
      code = 1;
    } else {
      dst[out++] = src[i];
      if (++code == 0xFF) {
        dst[code_index] = code;
        code_index = out++;
        code = 1;
      }
    }
  }
  dst[code_index] = code;
  return out;
}

uint8_t frame_encode(uint8_t *buffer, uint8_t type, uint8_t seq, uint8_t payload_length, uint8_t *out) {
  buffer[0] = type;
  buffer[1] = seq;
  uint8_t raw_length = (uint8_t)(FRAME_HEADER_BYTES + payload_length);
  uint16_t crc = crc16(buffer, raw_length);
  buffer[raw_length] = (uint8_t)crc;
  buffer[raw_length + 1] = (uint8_t)(crc >> 8);
  out[0] = 0;
  uint8_t encoded = (uint8_t)cobs_encode(buffer, (uint16_t)(raw_length + 2), out + 1);
  out[encoded + 1] = 0;
  return (uint8_t)(encoded + 2);
}

/* Out of line: feed() resets in three places. */
__attribute__((noinline)) void FrameDecoder::reset() {
  length = frame_bytes = block_remaining = block_code = 0;
  discarding = false;
  crc = 0xFFFF;
}

uint8_t FrameDecoder::bad(uint8_t reason) {
  frames_bad++;
  bytes_dropped = (uint16_t)(bytes_dropped + frame_bytes + 1);
  reset();
  return reason;
}

/* OUT_OF_LINE_THIS (config.h): the decoder's fields through this (-46 B, measured) */
OUT_OF_LINE_THIS uint8_t FrameDecoder::feed(uint8_t byte) {
  if (byte == 0) {
    if (discarding) {
      reset();
      return FRAME_NONE;
    }
    if (frame_bytes == 0) return FRAME_NONE; /* the leading delimiter, or idle */
    if (block_remaining != 0) return bad(FRAME_BAD_COBS);
    if (length < 4) return bad(FRAME_TOO_SHORT);
    if (crc != received_crc()) return bad(FRAME_BAD_CRC);
    frames_ok++;
    uint8_t kept_length = length;
    reset();
    length = kept_length; /* raw stays valid until the next byte is fed */
    return FRAME_OK;
  }
  if (discarding) {
    bytes_dropped++;
    return FRAME_NONE;
  }
  if (frame_bytes == 0) reset(); /* a new frame: forget the last one */
  frame_bytes++;
  bool append_zero = false;
  if (block_remaining == 0) { /* a code byte */
    append_zero = frame_bytes > 1 && block_code != 0xFF;
    block_code = byte;
    block_remaining = (uint8_t)(byte - 1);
    if (!append_zero) return FRAME_NONE;
    byte = 0;
  } else {
    block_remaining--;
  }
  if (length >= MAX_RAW_FRAME_BYTES) {
    uint8_t reason = bad(FRAME_OVERSIZE);
    discarding = true;
    return reason;
  }
  if (length >= 2) crc = crc16_update(crc, last[0]); /* the byte two back is not the CRC */
  last[0] = last[1];
  last[1] = byte;
  if (length < DECODER_KEPT_BYTES) raw[length] = byte;
  length++;
  return FRAME_NONE;
}
