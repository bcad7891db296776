/* frame_codec.h: the wire framing (protocol/codec.py's counterpart): a frame is
 * 0x00, COBS(type u8, seq u8, payload, crc16 LE), 0x00, the CRC being CRC-16/CCITT-FALSE over
 * type, seq and payload (avr-libc _crc_xmodem_update seeded 0xFFFF; check 0x29B1). The decoder
 * takes one byte at a time, undoes COBS as the bytes arrive (no second buffer) and resyncs at
 * the next 0x00, so a bad frame costs only itself. */
#ifndef MICROMOUSE_FRAME_CODEC_H
#define MICROMOUSE_FRAME_CODEC_H

#include <stdint.h>
#include "protocol_generated.h"

uint16_t crc16_update(uint16_t crc, uint8_t byte);
uint16_t crc16(const uint8_t *data, uint16_t length);

/* COBS-encode `length` bytes of src into dst (room for length + length / 254 + 1 bytes); returns
 * the encoded length. */
uint16_t cobs_encode(const uint8_t *src, uint16_t length, uint8_t *dst);

/* A frame buffer: FRAME_HEADER_BYTES of room before the payload for type and seq, and 2 after it
 * for the CRC, so a frame is encoded without copying the payload. */
#define FRAME_HEADER_BYTES 2
#define FRAME_BUFFER_BYTES MAX_RAW_FRAME_BYTES
/* The whole wire frame, delimiters included. */
#define FRAME_WIRE_BYTES (MAX_ENCODED_FRAME_BYTES + 2)

/* buffer[2 ..] holds the payload; writes type, seq and the CRC into buffer and the wire bytes
 * into out (FRAME_WIRE_BYTES); returns the wire length. */
uint8_t frame_encode(uint8_t *buffer, uint8_t type, uint8_t seq, uint8_t payload_length, uint8_t *out);

#define FRAME_NONE 0      /* no complete frame yet */
#define FRAME_OK 1        /* raw[0] type, raw[1] seq, raw[2..] payload (payload_length), CRC good */
#define FRAME_BAD_COBS 2
#define FRAME_TOO_SHORT 3
#define FRAME_OVERSIZE 4
#define FRAME_BAD_CRC 5

struct FrameDecoder {
  uint8_t raw[MAX_RAW_FRAME_BYTES];
  uint8_t length;          /* decoded bytes so far */
  uint8_t frame_bytes;     /* encoded bytes of the current frame so far */
  uint8_t block_remaining; /* data bytes left in the current COBS block */
  uint8_t block_code;
  bool discarding;         /* an oversize frame: drop bytes until the next 0x00 */
  uint32_t frames_ok;
  uint16_t frames_bad;
  uint16_t bytes_dropped;

  void reset();
  uint8_t feed(uint8_t byte);
  uint8_t payload_length() const { return (uint8_t)(length - 4); }

 private:
  uint8_t bad(uint8_t reason);
};

#endif /* MICROMOUSE_FRAME_CODEC_H */
