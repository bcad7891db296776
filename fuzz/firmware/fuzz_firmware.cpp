/* fuzz_firmware.cpp: libFuzzer target for the whole firmware's protocol handling, built from the
 * sketch sources and the native board (every .cpp of arduino/micromouse, and arduino/native/native_board.cpp)
 * with AddressSanitizer and UBSan (fuzz/Makefile).
 *
 * The input is a script of operations (so the fuzzer reaches the handlers behind the CRC):
 *   op 0..3  FRAME   type, seq, n, n payload bytes: a well-formed frame (COBS, good CRC) of any
 *                    type and any length 0..56, whatever the type's real payload size
 *   op 4     RAW     n, n bytes straight into the serial line (garbage, cut frames)
 *   op 5     ADVANCE t: let t * 4 ms of board time pass
 *   op 6     REBOOT  power off and on, keeping the EEPROM (what PARAM_SAVE wrote is loaded)
 *   op 7     SENSORS 8 bytes: IR readings; 2 bytes: encoder steps (the robot moves)
 * with 1 ms of board time after every operation, at most MAX_BOARD_MS in all (then the check). fuzz/seeds.py
 * writes the seeds: every golden vector as a FRAME op, and a few sessions.
 *
 * After the script the oracle checks what the board sent: every byte belongs to a well-formed
 * frame (good COBS and CRC, a known type with its exact payload size), the board's sequence
 * numbers have no gap (each boot starts again at 0), every ACK names a frame the host really
 * sent, and the board still answers a PING with a PONG of the same nonce within 500 ms. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <set>
#include <utility>
#include <vector>

#include "app.h"
#include "frame_codec.h"
#include "native_board.h"
#include "wire_check.h"

#define MAX_BOARD_MS 4000u
#define TX_BYTES_PER_MS 11 /* 115200 baud, the Nano's 63-byte TX ring */

namespace {

std::vector<uint8_t> host_stream;           /* every byte the host sent since the last boot */
std::vector<uint8_t> board_stream;          /* every byte the board sent since the last boot */
uint32_t board_ms;

void send_bytes(const uint8_t *data, size_t length) {
  for (size_t i = 0; i < length; i++) native.rx.push_back(data[i]);
  host_stream.insert(host_stream.end(), data, data + length);
}

void send_frame(uint8_t type, uint8_t seq, const uint8_t *payload, uint8_t length) {
  uint8_t buffer[FRAME_BUFFER_BYTES], out[FRAME_WIRE_BYTES];
  memcpy(buffer + FRAME_HEADER_BYTES, payload, length);
  uint8_t n = frame_encode(buffer, type, seq, length, out);
  send_bytes(out, n);
}

/* FUZZ_SELFTEST=1: one bit of the board's output is flipped, so the oracle must fail (the test
 * that proves it can). */
const bool selftest = getenv("FUZZ_SELFTEST") != 0;

void drain() {
  if (selftest && native.tx_out.size() > 4) native.tx_out[3] ^= 0x01;
  board_stream.insert(board_stream.end(), native.tx_out.begin(), native.tx_out.end());
  native.tx_out.clear();
}

/* Let `ms` of board time pass; the script's own operations stop at MAX_BOARD_MS. */
void advance(uint32_t ms, bool script = true) {
  for (uint32_t i = 0; i < ms && (!script || board_ms < MAX_BOARD_MS); i++, board_ms++) {
    native_board_advance_one_ms();
    app_loop();
  }
  drain();
}

/* The CRC-valid (type, seq) pairs in the host's stream: what an ACK may answer. */
std::set<std::pair<uint8_t, uint8_t> > host_requests() {
  std::set<std::pair<uint8_t, uint8_t> > sent;
  std::vector<uint8_t> raw;
  size_t start = 0;
  for (size_t i = 0; i <= host_stream.size(); i++) {
    if (i < host_stream.size() && host_stream[i] != 0) continue;
    if (i > start && wire::classify(&host_stream[start], i - start, &raw) == wire::OK)
      sent.insert(std::make_pair(raw[0], raw[1]));
    start = i + 1;
  }
  return sent;
}

/* Check the board's output since boot; returns the PONG nonces seen. */
std::vector<uint32_t> check_board_stream() {
  std::set<std::pair<uint8_t, uint8_t> > sent = host_requests();
  std::vector<uint32_t> pongs;
  std::vector<uint8_t> raw;
  int expected_seq = 0;
  size_t start = 0;
  for (size_t i = 0; i < board_stream.size(); i++) {
    if (board_stream[i] != 0) continue;
    size_t length = i - start;
    const uint8_t *frame = board_stream.data() + start;
    start = i + 1;
    if (length == 0) continue;
    if (wire::classify(frame, length, &raw) != wire::OK) wire::fail("the board sent a malformed frame", frame, length);
    int16_t payload = message_payload_bytes(raw[0]);
    if (payload < 0 || (size_t)payload != raw.size() - 4)
      wire::fail("the board sent an unknown type or a wrong payload length", frame, length);
    if (raw[1] != (uint8_t)expected_seq) wire::fail("a gap in the board's sequence numbers", frame, length);
    expected_seq = (raw[1] + 1) & 0xFF;
    if (raw[0] == MSG_ACK && !sent.count(std::make_pair(raw[2], raw[3])))
      wire::fail("an ACK for a frame the host never sent", frame, length);
    if (raw[0] == MSG_PONG) pongs.push_back(pg_get_u32(&raw[2]));
  }
  if (start != board_stream.size()) {
    /* a frame still being sent (the TX ring drains at the baud rate): let it finish */
  }
  return pongs;
}

void boot(bool keep_eeprom) {
  native_board_power_on(keep_eeprom);
  native.tx_bytes_per_ms = TX_BYTES_PER_MS;
  host_stream.clear();
  board_stream.clear();
  app_setup();
  drain();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  board_ms = 0;
  boot(false);
  advance(2);
  size_t i = 0;
  while (i < size && board_ms < MAX_BOARD_MS) {
    uint8_t op = data[i++] & 7;
    if (op <= 3) {
      if (i + 3 > size) break;
      uint8_t type = data[i], seq = data[i + 1], n = (uint8_t)(data[i + 2] % (MAX_PAYLOAD_BYTES + 1));
      i += 3;
      uint8_t payload[MAX_PAYLOAD_BYTES] = {0};
      size_t take = size - i < n ? size - i : n;
      memcpy(payload, data + i, take);
      i += take;
      send_frame(type, seq, payload, n);
    } else if (op == 4) {
      if (i >= size) break;
      size_t n = data[i++];
      if (n > size - i) n = size - i;
      send_bytes(data + i, n);
      i += n;
    } else if (op == 5) {
      if (i >= size) break;
      advance((uint32_t)data[i++] * 4u);
    } else if (op == 6) {
      advance(20); /* let the TX ring empty: a reboot cuts what is still in it */
      check_board_stream();
      native.rx.clear();
      boot(true);
    } else {
      if (i + 10 > size) break;
      for (int s = 0; s < 4; s++) native.ir_raw[s] = (uint16_t)(data[i + 2 * s] | (data[i + 2 * s + 1] << 8)) & 0x3FF;
      native.encoder_left += (int8_t)data[i + 8];
      native.encoder_right += (int8_t)data[i + 9];
      i += 10;
    }
    advance(1);
  }
  /* The board must still answer: PING every 10 ms for 500 ms (a busy TX line may drop some). */
  native.rx.clear();
  /* end any frame the script left open, so the PING is not glued to it */
  static const uint8_t delimiter = 0;
  send_bytes(&delimiter, 1);
  advance(5, false);
  std::vector<uint32_t> nonces;
  bool answered = false;
  for (int attempt = 0; attempt < 50 && !answered; attempt++) {
    uint32_t nonce = 0xA5000000u + (uint32_t)attempt;
    uint8_t payload[4];
    pg_put_u32(payload, nonce);
    send_frame(MSG_PING, (uint8_t)(200 + attempt), payload, 4);
    nonces.push_back(nonce);
    advance(10, false);
    std::vector<uint32_t> pongs = check_board_stream();
    for (size_t p = 0; p < pongs.size(); p++)
      for (size_t n = 0; n < nonces.size(); n++) answered |= pongs[p] == nonces[n];
  }
  advance(50, false);
  check_board_stream();
  if (!answered) wire::fail("no PONG within 500 ms after the script", data, size);
  return 0;
}
