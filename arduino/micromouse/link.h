/* link.h: the protocol handler (protocol/SPEC.md): frames in through the FrameDecoder, every
 * request answered (ACK with a Result; bad frames, unknown types, bad lengths, out-of-range and
 * NaN values get an error result and change nothing), retried requests deduplicated by
 * (type, seq, CRC), HELLO at boot, heartbeats, telemetry, events, parameter and map transfers
 * paced by the free TX space, calibration sampling. Never blocks: a frame that does not fit the
 * serial TX buffer is dropped and counted (DIAGNOSTICS.tx_frames_dropped). It reports the board
 * state of robot_state.h and commands the controller; what only the app can do it hands to the
 * LinkHandlers the app registered. */
#ifndef MICROMOUSE_LINK_H
#define MICROMOUSE_LINK_H

#include <stdint.h>
#include "tick_io.h"

/* What the link asks of the layer above it (the app), registered at link_init: the link
 * decodes a request and delivers it here, never naming the app. */
struct LinkHandlers {
  uint8_t (*set_mode)(uint8_t mode);          /* SET_MODE: a Result */
  void (*hil_sensor)(const uint8_t *payload); /* a checked HIL_SENSOR payload: one lock-stepped tick */
  void (*estop)();                            /* ESTOP: brake now */
};

struct LinkStats {
  uint16_t tx_frames_dropped;
  bool host_seen; /* a valid frame came: HELLO stops repeating */
};

extern LinkStats link_stats;

void link_init(const LinkHandlers &handlers);
/* Read and handle every waiting byte, continue transfers, send heartbeats and queued events. */
void link_poll();
void link_send_hello();
/* The EEPROM settings were invalid at boot: a LOG warning goes out when there is room. */
void link_report_defaults_restored();
/* HIL link lost while a run was active: a LOG warning goes out when there is room. */
void link_report_failsafe();
/* The HIL_ACTUATOR answer to the HIL_SENSOR frame `tick` (tick_actuators). */
void link_send_hil_actuator(uint32_t tick);
/* Called from the control tick: queues telemetry when due and the next calibration sample
 * (link_poll sends them). */
void link_tick(const SensorFrame &sensors);
/* Send queued controller events and wall updates (as many as fit). */
void link_flush_events();
/* One frame of `payload_length` payload bytes; false (and counted as dropped) when it does not fit. */
bool link_send(uint8_t type, const void *payload, uint8_t payload_length);
void link_log(uint8_t severity, const char *text_P);
uint32_t link_rx_frames_ok();
uint16_t link_rx_frames_bad();
uint16_t link_rx_bytes_dropped();

#endif /* MICROMOUSE_LINK_H */
