/* link.cpp: the protocol handler (see link.h). Every send builds its payload in a stack buffer
 * with room for the frame header and CRC (frame_codec.h) and goes out only when the whole frame
 * fits the serial TX buffer. */
#include "link.h"
#include <string.h>
#include "app.h"
#include "board.h"
#include "config.h"
#include "frame_codec.h"
#include "params.h"
#include "protocol_generated.h"

LinkStats link_stats;

static FrameDecoder decoder;
static uint8_t tx_seq;
static uint32_t last_heartbeat_ms, last_hello_ms, next_telemetry_ms;
static bool telemetry_pending;   /* due, sent by link_poll when it fits (app_sensors) */
static bool defaults_log_pending; /* the boot warning, waiting for TX space */
static bool failsafe_log_pending; /* the HIL link-loss warning, waiting for TX space */
static bool calibration_due;      /* a tick's readings wait to be sent as the next sample */

/* Retried requests: the last few answered (type, seq, crc) and their final result. */
#define DEDUPE_ENTRIES 3
struct AnsweredRequest {
  uint8_t type, seq, result;
  uint16_t crc;
  int16_t detail;
};
static AnsweredRequest answered[DEDUPE_ENTRIES];
static uint8_t answered_next;

/* One paced transfer at a time: PARAM_LIST or MAP_REQUEST. */
#define TRANSFER_NONE 0
#define TRANSFER_PARAMS 1
#define TRANSFER_MAP 2
static struct {
  uint8_t kind, type, seq, map_kind;
  uint16_t next, end;
  uint8_t result; /* the final ACK's */
  int16_t detail;
} transfer;

/* CALIBRATE_SAMPLE in progress. */
static struct {
  uint8_t remaining, total, index, seq;
  uint16_t crc;
} calibration;

/* The run a START_EXPLORE, RETURN_TO_START or SPEED_RUN started: answered IN_PROGRESS at once,
 * then (as the emulator) IN_PROGRESS with the visited share at each cell, and a final ACK when the
 * run ends: OK when it finished, FAILED when it failed or was stopped (STOP, ESTOP, failsafe). */
static struct {
  bool active, failed;
  uint8_t seq, progress_pct;
  uint16_t crc;
} long_command;

/* Wall updates still to send (WALLS): a cell and its four neighbours, one bit each. */
static int16_t walls_cell = -1;
static uint8_t walls_pending;

typedef uint8_t FrameBuffer[FRAME_BUFFER_BYTES];
#define PAYLOAD(buffer) ((buffer) + FRAME_HEADER_BYTES)

void link_init() {
  decoder.reset();
  decoder.frames_ok = 0;
  decoder.frames_bad = decoder.bytes_dropped = 0;
  memset(&link_stats, 0, sizeof link_stats);
  memset(answered, 0, sizeof answered);
  for (uint8_t i = 0; i < DEDUPE_ENTRIES; i++) answered[i].type = 0xFF;
  answered_next = 0;
  transfer.kind = TRANSFER_NONE;
  calibration.remaining = 0;
  long_command.active = false;
  tx_seq = 0;
  last_heartbeat_ms = last_hello_ms = next_telemetry_ms = 0;
  walls_cell = -1;
  walls_pending = 0;
  telemetry_pending = defaults_log_pending = failsafe_log_pending = calibration_due = false;
}

uint32_t link_rx_frames_ok() { return decoder.frames_ok; }
uint16_t link_rx_frames_bad() { return decoder.frames_bad; }
uint16_t link_rx_bytes_dropped() { return decoder.bytes_dropped; }

/* The frame goes straight from `buffer` into the TX ring, COBS-encoded on the way (each block's
 * code byte, then its bytes: no second buffer on the stack). A raw frame is shorter than 254
 * bytes, so its encoding is exactly one byte longer, plus the two delimiters. */
bool link_send(uint8_t type, uint8_t *buffer, uint8_t payload_length) {
  uint8_t raw_length = (uint8_t)(FRAME_HEADER_BYTES + payload_length + 2);
  if (board_serial_available_for_write() < (uint16_t)(raw_length + 3)) {
    link_stats.tx_frames_dropped++;
    return false;
  }
  buffer[0] = type;
  buffer[1] = tx_seq;
  uint16_t crc = crc16(buffer, (uint16_t)(raw_length - 2));
  buffer[raw_length - 2] = (uint8_t)crc;
  buffer[raw_length - 1] = (uint8_t)(crc >> 8);
  static const uint8_t DELIMITER = 0;
  board_serial_write(&DELIMITER, 1);
  uint8_t start = 0;
  for (;;) {
    uint8_t end = start;
    while (end < raw_length && buffer[end] != 0) end++;
    uint8_t code = (uint8_t)(end - start + 1);
    board_serial_write(&code, 1);
    board_serial_write(buffer + start, (uint8_t)(end - start));
    if (end >= raw_length) break;
    start = (uint8_t)(end + 1); /* the zero is implied by the code */
  }
  board_serial_write(&DELIMITER, 1);
  tx_seq++;
  return true;
}

static bool room_for(uint8_t payload_length) {
  /* worst case: delimiters, one COBS code byte, header, CRC */
  return board_serial_available_for_write() >= (uint16_t)(payload_length + 2 + 1 + 2 + 2);
}

static bool send_ack(uint8_t type, uint8_t seq, uint8_t result, uint8_t progress_pct, int16_t detail) {
  FrameBuffer buffer;
  AckMsg m = {type, seq, result, progress_pct, detail};
  ack_pack(&m, PAYLOAD(buffer));
  return link_send(MSG_ACK, buffer, MSG_ACK_PAYLOAD_BYTES);
}

static void remember_answer(uint8_t type, uint8_t seq, uint16_t crc, uint8_t result, int16_t detail) {
  AnsweredRequest &a = answered[answered_next];
  a.type = type;
  a.seq = seq;
  a.crc = crc;
  a.result = result;
  a.detail = detail;
  answered_next = (uint8_t)((answered_next + 1) % DEDUPE_ENTRIES);
}

static const AnsweredRequest *find_answer(uint8_t type, uint8_t seq, uint16_t crc) {
  for (uint8_t i = 0; i < DEDUPE_ENTRIES; i++)
    if (answered[i].type == type && answered[i].seq == seq && answered[i].crc == crc) return &answered[i];
  return 0;
}

/* Final answer of a request that changes state: remembered so a retry is not run twice. */
static void answer(uint8_t type, uint8_t seq, uint16_t crc, uint8_t result, int16_t detail) {
  remember_answer(type, seq, crc, result, detail);
  send_ack(type, seq, result, 100, detail);
}

/* 1 when the robot has stood in the cell (MAP_KIND_VISITED, the progress of a run). */
static uint8_t cell_visited(uint16_t cell) { return controller.is_visited(cell) ? 1 : 0; }

static uint16_t maze_cells() {
  return (uint16_t)controller.width * controller.height;
}

/* ---- long commands ---- */

static void start_long_command(uint8_t seq, uint16_t crc) {
  long_command.active = true;
  long_command.failed = false;
  long_command.seq = seq;
  long_command.crc = crc;
  long_command.progress_pct = 0;
  remember_answer(MSG_COMMAND, seq, crc, RESULT_IN_PROGRESS, -1);
  send_ack(MSG_COMMAND, seq, RESULT_IN_PROGRESS, 0, -1);
}

/* The final ACK; a retry of the command gets it from the dedupe memory from now on. */
static void finish_long_command(uint8_t result) {
  if (!long_command.active) return;
  long_command.active = false;
  for (uint8_t i = 0; i < DEDUPE_ENTRIES; i++) {
    AnsweredRequest &a = answered[i];
    if (a.type == MSG_COMMAND && a.seq == long_command.seq && a.crc == long_command.crc) a.result = result;
  }
  send_ack(MSG_COMMAND, long_command.seq, result, result == RESULT_OK ? 100 : long_command.progress_pct, -1);
}

/* After an event went out: RUN_FAILED marks the run failed; a cell entered updates the progress
 * (the share of the maze's cells visited, at most 99 % until the end). */
static void follow_long_command(uint8_t event_kind) {
  if (!long_command.active) return;
  if (event_kind == EVENT_KIND_RUN_FAILED) long_command.failed = true;
  if (event_kind != EVENT_KIND_CELL_ENTERED) return;
  uint16_t cells = maze_cells(), visited = 0;
  for (uint16_t i = 0; i < cells; i++) visited += cell_visited(i);
  uint16_t pct = cells ? (uint16_t)((uint32_t)visited * 100 / cells) : 0;
  if (pct > 99) pct = 99;
  if (pct != long_command.progress_pct && room_for(MSG_ACK_PAYLOAD_BYTES)) {
    long_command.progress_pct = (uint8_t)pct;
    send_ack(MSG_COMMAND, long_command.seq, RESULT_IN_PROGRESS, (uint8_t)pct, -1);
  }
}

/* The run is over (and all its events are out): the final ACK. */
static void end_long_command_if_done() {
  if (!long_command.active || controller.event_count || controller.run_active()) return;
  if (!room_for(MSG_ACK_PAYLOAD_BYTES)) return;
  bool ok = controller.phase == RUN_PHASE_FINISHED && !long_command.failed;
  finish_long_command(ok ? RESULT_OK : RESULT_FAILED);
}

void link_send_hello() {
  FrameBuffer buffer;
  HelloMsg m;
  m.protocol_version = PROTOCOL_VERSION;
  m.schema_hash = SCHEMA_HASH;
  m.firmware_major = FIRMWARE_MAJOR;
  m.firmware_minor = FIRMWARE_MINOR;
  m.firmware_patch = FIRMWARE_PATCH;
  m.board_kind = BOARD_KIND_FIRMWARE;
  m.mode = app_mode();
  m.maze_width = MAZE_MAX_WIDTH;
  m.maze_height = MAZE_MAX_HEIGHT;
  m.param_count = PARAM_COUNT;
  m.boot_count = app_stats.boot_count;
  m.reset_cause = app_stats.reset_cause;
  hello_pack(&m, PAYLOAD(buffer));
  link_send(MSG_HELLO, buffer, MSG_HELLO_PAYLOAD_BYTES);
}

void link_log(uint8_t severity, const char *text_P) {
  FrameBuffer buffer;
  LogMsg m;
  memset(&m, 0, sizeof m);
  m.severity = severity;
  strncpy_P(m.text, text_P, sizeof m.text);
  log_pack(&m, PAYLOAD(buffer));
  link_send(MSG_LOG, buffer, MSG_LOG_PAYLOAD_BYTES);
}

static void send_heartbeat(uint32_t now) {
  FrameBuffer buffer;
  HeartbeatMsg m = {now, controller.state, controller.phase, app_mode()};
  heartbeat_pack(&m, PAYLOAD(buffer));
  link_send(MSG_HEARTBEAT, buffer, MSG_HEARTBEAT_PAYLOAD_BYTES);
}

static void send_telemetry() {
  const SensorFrame &s = app_sensors;
  FrameBuffer buffer;
  TelemetryMsg m;
  const Controller &c = controller;
  m.time_ms = board_millis(); /* the board's clock, also in HIL mode (as the emulator) */
  m.state = c.state;
  m.phase = c.phase;
  m.cell_x = c.cell_x;
  m.cell_y = c.cell_y;
  m.heading = c.heading;
  m.flags = (uint8_t)(c.wall_flags() | (c.estop_latched ? 8 : 0) | (app_mode() == BOARD_MODE_HIL ? 16 : 0) |
                      (c.motion_active() ? 32 : 0));
  m.pose_x_mm = c.odometry.x_mm;
  m.pose_y_mm = c.odometry.y_mm;
  m.pose_theta_rad = c.odometry.theta_rad;
  m.encoder_left = s.encoder_left;
  m.encoder_right = s.encoder_right;
  m.speed_left_mm_s = round_to_i16(c.odometry.speed_left_mm_s);
  m.speed_right_mm_s = round_to_i16(c.odometry.speed_right_mm_s);
  m.pwm_left = app_actuators.pwm_left;
  m.pwm_right = app_actuators.pwm_right;
  m.profile_pwm = c.profile_pwm();
  m.pd_error = c.pd_error();
  for (uint8_t i = 0; i < 4; i++) m.ir_raw[i] = s.ir_raw[i] > 1023 ? 1023 : s.ir_raw[i];
  m.battery_mv = s.battery_mv;
  m.loop_time_us = app_stats.loop_time_us;
  telemetry_pack(&m, PAYLOAD(buffer));
  link_send(MSG_TELEMETRY, buffer, MSG_TELEMETRY_PAYLOAD_BYTES);
}

static void send_calibration_sample(const SensorFrame &s) {
  FrameBuffer buffer;
  CalibrationMsg m;
  m.sample_index = calibration.index;
  m.sample_count = calibration.total;
  for (uint8_t i = 0; i < 4; i++) m.ir_raw[i] = s.ir_raw[i] > 1023 ? 1023 : s.ir_raw[i];
  calibration_pack(&m, PAYLOAD(buffer));
  if (!link_send(MSG_CALIBRATION, buffer, MSG_CALIBRATION_PAYLOAD_BYTES)) return; /* next tick */
  calibration.index++;
  calibration.remaining--;
  if (calibration.remaining == 0) {
    remember_answer(MSG_COMMAND, calibration.seq, calibration.crc, RESULT_OK, -1);
    send_ack(MSG_COMMAND, calibration.seq, RESULT_OK, 100, -1);
  } else if (calibration.index % CALIBRATION_PROGRESS_EVERY == 0) {
    send_ack(MSG_COMMAND, calibration.seq, RESULT_IN_PROGRESS,
             (uint8_t)((uint16_t)calibration.index * 100 / calibration.total), -1);
  }
}

void link_tick(const SensorFrame &) {
  if (calibration.remaining) calibration_due = true;
}

void link_send_hil_actuator(uint32_t tick) {
  FrameBuffer buffer;
  HilActuatorMsg m = {tick, app_actuators.pwm_left, app_actuators.pwm_right, app_actuators.mode_left,
                      app_actuators.mode_right, 0, controller.state};
  hil_actuator_pack(&m, PAYLOAD(buffer));
  link_send(MSG_HIL_ACTUATOR, buffer, MSG_HIL_ACTUATOR_PAYLOAD_BYTES);
}

/* TELEMETRY at telemetry_rate_hz on the board's clock, in both modes: in HIL mode it goes on
 * while the host sends no frames (the failsafe's stopped motors are seen). Queued when due, sent
 * as soon as it fits; a newer one replaces it. */
static void schedule_telemetry(uint32_t now) {
  uint16_t rate_hz = (uint16_t)param_value(PARAM_TELEMETRY_RATE_HZ);
  if (!rate_hz || (int32_t)(now - next_telemetry_ms) < 0) return;
  if (telemetry_pending) link_stats.tx_frames_dropped++;
  telemetry_pending = true;
  uint32_t interval_ms = 1000UL / rate_hz;
  next_telemetry_ms += interval_ms;
  if ((int32_t)(now - next_telemetry_ms) >= 0) next_telemetry_ms = now + interval_ms;
}

/* ---- transfers ---- */

static void send_param_value(uint8_t index, uint8_t *buffer) {
  ParamInfo info;
  param_info(index, &info);
  ParamValueMsg m;
  memset(&m, 0, sizeof m);
  m.index = index;
  m.count = PARAM_COUNT;
  m.type = info.type;
  m.value = param_value(index);
  m.min = info.min_value;
  m.max = info.max_value;
  m.default_ = info.default_value;
  strncpy_P(m.unit, info.unit, sizeof m.unit);
  strncpy_P(m.name, info.name, sizeof m.name);
  param_value_pack(&m, PAYLOAD(buffer));
}

static bool send_map_chunk(uint8_t kind, uint16_t offset, uint8_t count) {
  FrameBuffer buffer;
  MapChunkMsg m;
  memset(&m, 0, sizeof m);
  const KnownMap &map = controller.navigator.known_map();
  m.kind = kind;
  m.width = map.width;
  m.height = map.height;
  m.offset = offset;
  m.count = count;
  for (uint8_t i = 0; i < count; i++) {
    uint16_t cell = (uint16_t)(offset + i);
    if (kind == MAP_KIND_WALLS) m.data[i] = map.cell_at_index(cell);
    else if (kind == MAP_KIND_FLOOD) m.data[i] = controller.navigator.flood_distance(cell);
    else m.data[i] = cell_visited(cell);
  }
  map_chunk_pack(&m, PAYLOAD(buffer));
  return link_send(MSG_MAP_CHUNK, buffer, MSG_MAP_CHUNK_PAYLOAD_BYTES);
}

static void continue_transfer() {
  while (transfer.kind != TRANSFER_NONE) {
    if (transfer.next >= transfer.end) {
      if (!room_for(MSG_ACK_PAYLOAD_BYTES)) return;
      send_ack(transfer.type, transfer.seq, transfer.result, 100, transfer.detail);
      transfer.kind = TRANSFER_NONE;
      return;
    }
    if (transfer.kind == TRANSFER_PARAMS) {
      if (!room_for(MSG_PARAM_VALUE_PAYLOAD_BYTES)) return;
      FrameBuffer buffer;
      send_param_value((uint8_t)transfer.next, buffer);
      if (!link_send(MSG_PARAM_VALUE, buffer, MSG_PARAM_VALUE_PAYLOAD_BYTES)) return;
      transfer.next++;
    } else {
      if (!room_for(MSG_MAP_CHUNK_PAYLOAD_BYTES)) return;
      uint16_t left = (uint16_t)(transfer.end - transfer.next);
      uint8_t count = (uint8_t)(left > 48 ? 48 : left);
      if (!send_map_chunk(transfer.map_kind, transfer.next, count)) return;
      transfer.next = (uint16_t)(transfer.next + count);
    }
  }
}

/* Start a paced transfer answered by a final ACK (result, detail); false when one is running. */
static bool start_transfer(uint8_t kind, uint8_t type, uint8_t seq, uint16_t first, uint16_t end,
                           uint8_t result, int16_t detail) {
  if (transfer.kind != TRANSFER_NONE) return false;
  transfer.kind = kind;
  transfer.type = type;
  transfer.seq = seq;
  transfer.next = first;
  transfer.end = end;
  transfer.result = result;
  transfer.detail = detail;
  continue_transfer();
  return true;
}

/* ---- requests ---- */

static void handle_param_set(uint8_t seq, uint16_t crc, const uint8_t *payload) {
  ParamSetMsg m;
  param_set_unpack(payload, &m);
  if (m.index >= PARAM_COUNT) { answer(MSG_PARAM_SET, seq, crc, RESULT_UNKNOWN_PARAM, m.index); return; }
  bool shapes_maze = m.index == PARAM_MAZE_WIDTH || m.index == PARAM_MAZE_HEIGHT;
  bool shapes_run = shapes_maze || m.index == PARAM_GOAL_X || m.index == PARAM_GOAL_Y ||
                    m.index == PARAM_GOAL_WIDTH || m.index == PARAM_GOAL_HEIGHT ||
                    m.index == PARAM_EXPLORE_UNTIL_PROVEN;
  uint8_t result;
  float before = param_value(m.index);
  if (shapes_run && controller.run_active()) result = RESULT_BUSY;
  else result = param_set(m.index, m.value);
  if (result == RESULT_OK && shapes_maze && param_value(m.index) != before) app_maze_params_changed();
  remember_answer(MSG_PARAM_SET, seq, crc, result, m.index);
  /* PARAM_VALUE (the value now in force), then the ACK, paced by the TX space */
  if (!start_transfer(TRANSFER_PARAMS, MSG_PARAM_SET, seq, m.index, (uint16_t)(m.index + 1), result, m.index))
    send_ack(MSG_PARAM_SET, seq, result, 100, m.index);
}

static void handle_command(uint8_t seq, uint16_t crc, const uint8_t *payload) {
  CommandMsg m;
  command_unpack(payload, &m);
  int16_t detail = -1;
  uint8_t result = RESULT_OK;
  switch (m.command) {
    case COMMAND_START_EXPLORE:
    case COMMAND_RETURN_TO_START:
    case COMMAND_SPEED_RUN:
      if (long_command.active) {
        /* a return cuts a running exploration short, which still owes its final ACK */
        if (m.command == COMMAND_RETURN_TO_START) result = controller.return_to_start();
        else result = RESULT_BUSY;
        break;
      }
      if (m.command == COMMAND_START_EXPLORE) result = controller.start_explore(m.arg_a, !(m.arg_b == 255 && m.arg_c == 255), m.arg_b, m.arg_c,
                                                                &detail);
      else if (m.command == COMMAND_RETURN_TO_START) result = controller.return_to_start();
      else result = controller.speed_run();
      if (result != RESULT_OK) break;
      start_long_command(seq, crc);
      return; /* the final ACK follows when the run ends */
    case COMMAND_STOP:
      result = controller.stop();
      calibration.remaining = 0;
      finish_long_command(RESULT_FAILED);
      break;
    case COMMAND_ESTOP:
      app_estop();
      finish_long_command(RESULT_FAILED);
      result = RESULT_OK;
      break;
    case COMMAND_RESET_MAZE: result = controller.reset_maze(); break;
    case COMMAND_CALIBRATE_SAMPLE:
      if (m.arg_value < 1 || m.arg_value > 255) { result = RESULT_OUT_OF_RANGE; detail = 4; break; }
      if (calibration.remaining) { result = RESULT_BUSY; break; }
      if (controller.run_active()) { result = RESULT_BUSY; break; }
      calibration.remaining = calibration.total = (uint8_t)m.arg_value;
      calibration.index = 0;
      calibration.seq = seq;
      calibration.crc = crc;
      remember_answer(MSG_COMMAND, seq, crc, RESULT_IN_PROGRESS, -1);
      send_ack(MSG_COMMAND, seq, RESULT_IN_PROGRESS, 0, -1);
      return; /* the final ACK follows the last sample */
    case COMMAND_SET_TELEMETRY_RATE:
      if (m.arg_value > 1000) { result = RESULT_OUT_OF_RANGE; detail = 4; break; }
      result = param_set(PARAM_TELEMETRY_RATE_HZ, (float)m.arg_value);
      next_telemetry_ms = 0;
      break;
    case COMMAND_SET_MODE: result = app_set_mode(m.arg_a); if (result == RESULT_OUT_OF_RANGE) detail = 1; break;
    case COMMAND_SET_POSE: result = controller.set_pose(m.arg_a, m.arg_b, m.arg_c, &detail); break;
    case COMMAND_REQUEST_DIAGNOSTICS: {
      FrameBuffer buffer;
      DiagnosticsMsg d;
      d.flood_cycles = app_stats.flood_cycles;
      d.tick_cycles_max = app_stats.tick_cycles_max;
      d.tick_cycles_last = app_stats.tick_cycles_last;
      d.stack_free_bytes = board_stack_free_bytes();
      d.rx_frames_ok = decoder.frames_ok;
      d.rx_frames_bad = decoder.frames_bad;
      d.rx_bytes_dropped = decoder.bytes_dropped;
      d.tx_frames_dropped = link_stats.tx_frames_dropped;
      d.ticks_overrun = app_stats.ticks_overrun;
      diagnostics_pack(&d, PAYLOAD(buffer));
      link_send(MSG_DIAGNOSTICS, buffer, MSG_DIAGNOSTICS_PAYLOAD_BYTES);
      break;
    }
    default:
      result = RESULT_UNKNOWN_COMMAND;
      detail = 0;
      break;
  }
  answer(MSG_COMMAND, seq, crc, result, detail);
}

static void handle_map_request(uint8_t seq, const uint8_t *payload) {
  MapRequestMsg m;
  map_request_unpack(payload, &m);
  uint16_t cells = (uint16_t)controller.width * controller.height;
  if (m.kind > MAP_KIND_VISITED) { send_ack(MSG_MAP_REQUEST, seq, RESULT_OUT_OF_RANGE, 100, 0); return; }
  if (m.offset >= cells) { send_ack(MSG_MAP_REQUEST, seq, RESULT_OUT_OF_RANGE, 100, 1); return; }
  uint16_t count = m.count ? m.count : (uint16_t)(cells - m.offset);
  if (count > cells - m.offset) { send_ack(MSG_MAP_REQUEST, seq, RESULT_OUT_OF_RANGE, 100, 2); return; }
  if (transfer.kind != TRANSFER_NONE) { send_ack(MSG_MAP_REQUEST, seq, RESULT_BUSY, 100, -1); return; }
  transfer.map_kind = m.kind;
  start_transfer(TRANSFER_MAP, MSG_MAP_REQUEST, seq, m.offset, (uint16_t)(m.offset + count), RESULT_OK, -1);
}

/* A frame with a good CRC that the SPEC's receiver still drops (unknown_type, bad_length): counted
 * as bad, not as received, as the emulator does. */
static void count_dropped_frame() {
  decoder.frames_ok--;
  decoder.frames_bad++;
  decoder.bytes_dropped = (uint16_t)(decoder.bytes_dropped + decoder.length + 2);
}

static void handle_frame() {
  const uint8_t *raw = decoder.raw;
  uint8_t type = raw[0], seq = raw[1];
  const uint8_t *payload = raw + 2;
  uint8_t length = decoder.payload_length();
  uint16_t crc = (uint16_t)(raw[decoder.length - 2] | (raw[decoder.length - 1] << 8));
  link_stats.last_rx_ms = board_millis();
  link_stats.host_seen = true;
  int16_t expected = message_payload_bytes(type);
  bool accepted = type == MSG_HEARTBEAT || type == MSG_PING || type == MSG_HELLO ||
                  type == MSG_MAP_REQUEST || type == MSG_PARAM_GET || type == MSG_PARAM_SET ||
                  type == MSG_PARAM_LIST || type == MSG_PARAM_SAVE || type == MSG_PARAM_RESET ||
                  type == MSG_COMMAND || type == MSG_HIL_SENSOR;
  if (expected < 0 || !accepted) {
    count_dropped_frame();
    send_ack(type, seq, RESULT_UNKNOWN_TYPE, 100, type);
    return;
  }
  if (type == MSG_HELLO) { link_send_hello(); return; } /* a HELLO from the host asks for ours */
  if (length != (uint8_t)expected) {
    count_dropped_frame();
    send_ack(type, seq, RESULT_BAD_LENGTH, 100, expected);
    return;
  }
  bool changes_state = type == MSG_PARAM_SET || type == MSG_PARAM_SAVE || type == MSG_PARAM_RESET ||
                       type == MSG_COMMAND;
  if (changes_state) {
    const AnsweredRequest *previous = find_answer(type, seq, crc);
    if (previous) { /* a retry: answer again, run nothing */
      bool running = type == MSG_COMMAND && previous->result == RESULT_IN_PROGRESS;
      send_ack(type, seq, previous->result, running ? 0 : 100, previous->detail);
      return;
    }
  }
  switch (type) {
    case MSG_HEARTBEAT: break;
    case MSG_PING: {
      FrameBuffer buffer;
      PongMsg m = {pg_get_u32(payload), board_millis()};
      pong_pack(&m, PAYLOAD(buffer));
      link_send(MSG_PONG, buffer, MSG_PONG_PAYLOAD_BYTES);
      break;
    }
    case MSG_HIL_SENSOR: {
      if (app_mode() != BOARD_MODE_HIL) { send_ack(type, seq, RESULT_NOT_IN_HIL, 100, -1); break; }
      HilSensorMsg m;
      hil_sensor_unpack(payload, &m);
      for (uint8_t i = 0; i < 4; i++)
        if (m.ir_raw[i] > 1023) { send_ack(type, seq, RESULT_OUT_OF_RANGE, 100, 2); return; }
      app_hil_sensor(m);
      break;
    }
    case MSG_PARAM_GET: {
      uint8_t index = payload[0];
      if (index >= PARAM_COUNT) { send_ack(type, seq, RESULT_UNKNOWN_PARAM, 100, index); break; }
      if (!start_transfer(TRANSFER_PARAMS, type, seq, index, (uint16_t)(index + 1), RESULT_OK, index))
        send_ack(type, seq, RESULT_BUSY, 100, -1);
      break;
    }
    case MSG_PARAM_SET: handle_param_set(seq, crc, payload); break;
    case MSG_PARAM_LIST:
      if (!start_transfer(TRANSFER_PARAMS, type, seq, 0, PARAM_COUNT, RESULT_OK, -1))
        send_ack(type, seq, RESULT_BUSY, 100, -1);
      break;
    case MSG_PARAM_SAVE: answer(type, seq, crc, params_save(), -1); break;
    case MSG_PARAM_RESET: {
      if (controller.run_active()) { answer(type, seq, crc, RESULT_BUSY, -1); break; }
      params_reset_defaults();
      app_maze_params_changed();
      answer(type, seq, crc, RESULT_OK, -1);
      break;
    }
    case MSG_COMMAND: handle_command(seq, crc, payload); break;
    case MSG_MAP_REQUEST: handle_map_request(seq, payload); break;
    default: break;
  }
}

/* ---- events ---- */

static bool send_event(const QueuedEvent &e) {
  FrameBuffer buffer;
  EventMsg m = {e.kind, e.phase, e.cell_x, e.cell_y, e.heading, e.time_ms, e.count, e.turns, e.floods,
                e.duration_ms};
  /* FAILSAFE is the board's own event, noticed when no sensor frame came: stamped with the
   * board's clock (as the emulator does); the controller's events carry their tick's time */
  if (e.kind == EVENT_KIND_FAILSAFE) m.time_ms = board_millis();
  event_pack(&m, PAYLOAD(buffer));
  return link_send(MSG_EVENT, buffer, MSG_EVENT_PAYLOAD_BYTES);
}

static bool send_walls(uint16_t cell) {
  FrameBuffer buffer;
  const KnownMap &map = controller.navigator.known_map();
  WallsMsg m = {(uint8_t)(cell % map.width), (uint8_t)(cell / map.width), map.cell_at_index(cell),
                controller.navigator.flood_distance(cell)};
  walls_pack(&m, PAYLOAD(buffer));
  return link_send(MSG_WALLS, buffer, MSG_WALLS_PAYLOAD_BYTES);
}

void link_flush_events() {
  if (controller.wall_update_cell >= 0) { /* the sensed cell and its neighbours */
    walls_cell = controller.wall_update_cell;
    walls_pending = controller.wall_update_mask; /* bit 0 the cell, bit 1 + d its neighbour d */
    controller.wall_update_cell = -1;
  }
  while (walls_pending && room_for(MSG_WALLS_PAYLOAD_BYTES)) {
    uint8_t bit = 0;
    while (!(walls_pending & (1 << bit))) bit++;
    walls_pending &= (uint8_t)~(1 << bit);
    uint8_t width = controller.width;
    uint8_t x = (uint8_t)(walls_cell % width), y = (uint8_t)(walls_cell / width);
    if (bit > 0) {
      uint8_t d = (uint8_t)(bit - 1);
      int16_t nx = (int16_t)x + dir_dx(d), ny = (int16_t)y + dir_dy(d);
      if (!controller.navigator.known_map().in_bounds(nx, ny)) continue;
      send_walls((uint16_t)(ny * width + nx));
    } else {
      send_walls((uint16_t)walls_cell);
    }
  }
  QueuedEvent e;
  while (controller.event_count && room_for(MSG_EVENT_PAYLOAD_BYTES)) {
    controller.pop_event(&e);
    send_event(e);
    follow_long_command(e.kind);
  }
  end_long_command_if_done();
}

void link_report_defaults_restored() { defaults_log_pending = true; }
void link_report_failsafe() { failsafe_log_pending = true; }

static const char LOG_DEFAULTS[] PROGMEM = "EEPROM settings invalid: defaults restored";
static const char LOG_FAILSAFE[] PROGMEM = "HIL link lost: motors stopped";

void link_poll() {
  /* Backpressure: a request is read only when its whole answer fits the TX buffer; until then
   * its bytes wait in the RX buffer. Bounded, so the loop comes round. */
  for (uint8_t budget = 0; budget < 64; budget++) {
    if (board_serial_available_for_write() < FRAME_WIRE_BYTES) break;
    int16_t byte = board_serial_read();
    if (byte < 0) break;
    if (decoder.feed((uint8_t)byte) == FRAME_OK) handle_frame();
  }
  continue_transfer();
  if (calibration_due) {
    calibration_due = false;
    send_calibration_sample(app_sensors);
  }
  schedule_telemetry(board_millis());
  if (telemetry_pending && room_for(MSG_TELEMETRY_PAYLOAD_BYTES)) {
    send_telemetry();
    telemetry_pending = false;
  }
  if (failsafe_log_pending && room_for(MSG_LOG_PAYLOAD_BYTES)) {
    link_log(SEVERITY_WARNING, LOG_FAILSAFE);
    failsafe_log_pending = false;
  }
  if (defaults_log_pending && room_for(MSG_LOG_PAYLOAD_BYTES)) {
    link_log(SEVERITY_WARNING, LOG_DEFAULTS);
    defaults_log_pending = false;
  }
  link_flush_events();
  uint32_t now = board_millis();
  if (now - last_heartbeat_ms >= HEARTBEAT_PERIOD_MS && room_for(MSG_HEARTBEAT_PAYLOAD_BYTES)) {
    last_heartbeat_ms = now; /* due: waits for TX space (a telemetry frame may just have gone) */
    send_heartbeat(now);
  }
  if (!link_stats.host_seen && now - last_hello_ms >= HELLO_REPEAT_MS) {
    last_hello_ms = now;
    link_send_hello();
  }
}
