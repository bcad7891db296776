/* frame_codec.h: the wire framing (protocol/codec.py's counterpart): a frame is
 * 0x00, COBS(type u8, seq u8, payload, crc16 LE), 0x00, the CRC being CRC-16/CCITT-FALSE over
 * type, seq and payload (avr-libc _crc_xmodem_update seeded 0xFFFF; check 0x29B1). The decoder
 * takes one byte at a time, undoes COBS and runs the CRC as the bytes arrive and resyncs at the
 * next 0x00, so a bad frame costs only itself. It keeps only the first DECODER_KEPT_BYTES of a
 * frame (a whole request: the board reads no longer payload) but checks every frame up to the
 * SPEC's 60 raw bytes, so a longer frame of a type the board does not take still gets its
 * UNKNOWN_TYPE or BAD_LENGTH answer (for SRAM: 30 bytes instead of 60). */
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

/* The largest payload the board takes (HIL_SENSOR; link.cpp asserts every request fits). */
#define DECODER_KEPT_PAYLOAD_BYTES MSG_HIL_SENSOR_PAYLOAD_BYTES
#define DECODER_KEPT_BYTES (FRAME_HEADER_BYTES + DECODER_KEPT_PAYLOAD_BYTES + 2)

struct FrameDecoder {
  uint8_t raw[DECODER_KEPT_BYTES]; /* the frame's first bytes: type, seq, payload, CRC of a request */
  uint8_t length;          /* decoded bytes so far (raw holds the first DECODER_KEPT_BYTES) */
  uint8_t frame_bytes;     /* encoded bytes of the current frame so far */
  uint8_t block_remaining; /* data bytes left in the current COBS block */
  uint8_t block_code;
  bool discarding;         /* an oversize frame: drop bytes until the next 0x00 */
  uint8_t last[2];         /* the last two decoded bytes: the CRC when the frame ends */
  uint16_t crc;            /* over the decoded bytes but the last two */
  uint32_t frames_ok;
  uint16_t frames_bad;
  uint16_t bytes_dropped;

  void reset();
  uint8_t feed(uint8_t byte);
  uint8_t payload_length() const { return (uint8_t)(length - 4); }
  /* The CRC the frame carried (valid after FRAME_OK). */
  uint16_t received_crc() const { return (uint16_t)(last[0] | (uint16_t)last[1] << 8); }

 private:
  uint8_t bad(uint8_t reason);
};

#endif /* MICROMOUSE_FRAME_CODEC_H */
