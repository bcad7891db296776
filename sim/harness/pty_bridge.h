/* pty_bridge.h: connects a simulated USART to a pseudo-terminal, serviced from the simulation
 * thread (no second thread touching the simulator), paced at the firmware's baud rate. */
#ifndef MMSIM_PTY_BRIDGE_H
#define MMSIM_PTY_BRIDGE_H

#include <stddef.h>
#include <stdint.h>
#include <sim_avr.h>

#define PTY_BRIDGE_BUFFER_BYTES 65536

typedef struct pty_bridge_t {
	avr_t *avr;
	int master_fd;
	int slave_fd;              /* kept open so the master never reads EIO when a client closes;
	                              -1 when watching for clients (pty_bridge_open's watch_clients) */
	int client_connected;      /* watching: a client has the pty open */
	int inotify_fd;            /* watching: open/close events of the slave, -1 = use POLLHUP */
	int open_count;            /* watching with inotify: opens minus closes of the slave */
	int client_opened;         /* watching: set when a client opened it; the caller clears it */
	char slave_name[128];
	avr_irq_t *uart_input_irq; /* bytes from the host go in here */
	int uart_full;             /* the USART's receive FIFO said XOFF */
	avr_cycle_count_t last_push_cycle;
	/* host -> firmware bytes read from the pty, not yet accepted by the USART */
	uint8_t to_avr[4096];
	size_t to_avr_start, to_avr_end;
	/* firmware -> host bytes not yet written to the pty (ring) */
	uint8_t to_host[PTY_BRIDGE_BUFFER_BYTES];
	size_t to_host_start, to_host_count;
	uint64_t bytes_to_host, bytes_to_avr, bytes_dropped_to_host;
} pty_bridge_t;

/* Opens the pty and hooks USART `uart` ('0'). With `watch_clients`, the bridge does not keep the
 * slave side open itself, so it can tell when a client opens the pty (client_opened), like the
 * DTR line of a USB serial adapter. Returns 0, or -1 with errno set. */
int pty_bridge_open(pty_bridge_t *bridge, avr_t *avr, char uart, int watch_clients);
/* Moves bytes both ways without blocking; call it often (every few thousand cycles). */
void pty_bridge_service(pty_bridge_t *bridge);
/* Non-zero when bytes are waiting to be written to the pty. */
int pty_bridge_has_output(const pty_bridge_t *bridge);
/* A reset of the MCU empties the USART: forget the XOFF state. */
void pty_bridge_on_reset(pty_bridge_t *bridge);

#endif
