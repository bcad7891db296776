/* pty_bridge.c: the USART <-> pty bridge. simavr's own uart_pty part feeds the USART from a
 * second thread, which races the simulator's cycle-timer list and makes lock-step runs depend on
 * thread timing; this bridge does the same job from the simulation loop, so byte arrival is
 * deterministic in simulated time and nothing touches the simulator from another thread. */
#include "pty_bridge.h"

#include <avr_uart.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <pty.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

/* ATmega328P USART0 registers (data-space addresses, datasheet section 30) */
#define REG_UCSR0A 0xC0
#define REG_UCSR0B 0xC1
#define REG_UBRR0L 0xC4
#define REG_UBRR0H 0xC5
#define BIT_U2X0 1
#define BIT_RXEN0 4
#define BITS_PER_FRAME 10 /* start + 8 data + stop */

static void on_uart_output(struct avr_irq_t *irq, uint32_t value, void *param)
{
	(void)irq;
	pty_bridge_t *bridge = param;
	if (bridge->to_host_count == PTY_BRIDGE_BUFFER_BYTES) {
		/* nobody reads the pty: drop the oldest byte, like a serial line nobody listens to */
		bridge->to_host_start = (bridge->to_host_start + 1) % PTY_BRIDGE_BUFFER_BYTES;
		bridge->to_host_count--;
		bridge->bytes_dropped_to_host++;
	}
	size_t end = (bridge->to_host_start + bridge->to_host_count) % PTY_BRIDGE_BUFFER_BYTES;
	bridge->to_host[end] = (uint8_t)value;
	bridge->to_host_count++;
	bridge->bytes_to_host++;
}

static void on_uart_xon(struct avr_irq_t *irq, uint32_t value, void *param)
{
	(void)irq;
	pty_bridge_t *bridge = param;
	if (value)
		bridge->uart_full = 0;
}

static void on_uart_xoff(struct avr_irq_t *irq, uint32_t value, void *param)
{
	(void)irq;
	pty_bridge_t *bridge = param;
	bridge->uart_full = value ? 1 : 0;
}

static uint32_t cycles_per_byte(const pty_bridge_t *bridge)
{
	const uint8_t *data = bridge->avr->data;
	uint32_t ubrr = data[REG_UBRR0L] | ((uint32_t)(data[REG_UBRR0H] & 0x0F) << 8);
	uint32_t cycles_per_bit = (data[REG_UCSR0A] & (1 << BIT_U2X0)) ? 8 * (ubrr + 1) : 16 * (ubrr + 1);
	return cycles_per_bit * BITS_PER_FRAME;
}

int pty_bridge_open(pty_bridge_t *bridge, avr_t *avr, char uart, int watch_clients)
{
	memset(bridge, 0, sizeof(*bridge));
	bridge->avr = avr;
	if (openpty(&bridge->master_fd, &bridge->slave_fd, bridge->slave_name, NULL, NULL) < 0)
		return -1;
	struct termios settings;
	if (tcgetattr(bridge->slave_fd, &settings) == 0) {
		cfmakeraw(&settings);
		tcsetattr(bridge->slave_fd, TCSANOW, &settings);
	}
	fcntl(bridge->master_fd, F_SETFL, fcntl(bridge->master_fd, F_GETFL) | O_NONBLOCK);
	fcntl(bridge->master_fd, F_SETFD, FD_CLOEXEC);
	fcntl(bridge->slave_fd, F_SETFD, FD_CLOEXEC);
	bridge->inotify_fd = -1;
	if (watch_clients) {
		/* inotify reports every open and close of the slave, even a close and reopen faster
		 * than our polling; without it, the master's POLLHUP (no slave open) is the sign */
		close(bridge->slave_fd);
		bridge->slave_fd = -1;
		bridge->inotify_fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
		if (bridge->inotify_fd >= 0 &&
		    inotify_add_watch(bridge->inotify_fd, bridge->slave_name, IN_OPEN | IN_CLOSE) < 0) {
			close(bridge->inotify_fd);
			bridge->inotify_fd = -1;
		}
	}

	/* the USART's console echo would print the firmware's bytes on our stdout: turn it off, and
	 * turn off its "sleep when the firmware polls" trick, which would slow a full-speed run */
	uint32_t flags = 0;
	avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS(uart), &flags);
	avr_irq_t *output = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUTPUT);
	bridge->uart_input_irq = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_INPUT);
	avr_irq_t *xon = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUT_XON);
	avr_irq_t *xoff = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ(uart), UART_IRQ_OUT_XOFF);
	if (!output || !bridge->uart_input_irq) {
		errno = ENODEV;
		return -1;
	}
	avr_irq_register_notify(output, on_uart_output, bridge);
	if (xon)
		avr_irq_register_notify(xon, on_uart_xon, bridge);
	if (xoff)
		avr_irq_register_notify(xoff, on_uart_xoff, bridge);
	return 0;
}

static void read_from_host(pty_bridge_t *bridge)
{
	if (bridge->to_avr_start == bridge->to_avr_end)
		bridge->to_avr_start = bridge->to_avr_end = 0;
	size_t room = sizeof(bridge->to_avr) - bridge->to_avr_end;
	if (room == 0)
		return;
	ssize_t got = read(bridge->master_fd, bridge->to_avr + bridge->to_avr_end, room);
	if (got > 0)
		bridge->to_avr_end += (size_t)got;
}

static void feed_uart(pty_bridge_t *bridge)
{
	avr_t *avr = bridge->avr;
	/* hold the host's bytes until the firmware enables its receiver (at boot, after a reset) */
	if (bridge->to_avr_start == bridge->to_avr_end || !(avr->data[REG_UCSR0B] & (1 << BIT_RXEN0))) {
		bridge->last_push_cycle = avr->cycle;
		return;
	}
	/* no faster than the line's baud rate: the USART then holds at most a byte or two */
	uint32_t per_byte = cycles_per_byte(bridge);
	while (!bridge->uart_full && bridge->to_avr_start < bridge->to_avr_end &&
	       avr->cycle >= bridge->last_push_cycle + per_byte) {
		avr_raise_irq(bridge->uart_input_irq, bridge->to_avr[bridge->to_avr_start++]);
		bridge->bytes_to_avr++;
		bridge->last_push_cycle += per_byte;
		if (avr->cycle > bridge->last_push_cycle + 4 * per_byte)
			bridge->last_push_cycle = avr->cycle - per_byte; /* an idle line: no burst credit */
	}
}

static void write_to_host(pty_bridge_t *bridge)
{
	while (bridge->to_host_count > 0) {
		size_t chunk = bridge->to_host_count;
		if (bridge->to_host_start + chunk > PTY_BRIDGE_BUFFER_BYTES)
			chunk = PTY_BRIDGE_BUFFER_BYTES - bridge->to_host_start;
		ssize_t written = write(bridge->master_fd, bridge->to_host + bridge->to_host_start, chunk);
		if (written <= 0)
			return; /* EAGAIN: the pty's buffer is full; try again at the next service */
		bridge->to_host_start = (bridge->to_host_start + (size_t)written) % PTY_BRIDGE_BUFFER_BYTES;
		bridge->to_host_count -= (size_t)written;
	}
}

static void client_opened(pty_bridge_t *bridge)
{
	bridge->client_opened = 1;
	tcflush(bridge->master_fd, TCIOFLUSH); /* nothing from before the open reaches the client */
}

static void watch_client_events(pty_bridge_t *bridge)
{
	char events[4096] __attribute__((aligned(__alignof__(struct inotify_event))));
	ssize_t got;
	while ((got = read(bridge->inotify_fd, events, sizeof(events))) > 0) {
		for (char *cursor = events; cursor < events + got;) {
			const struct inotify_event *event = (const struct inotify_event *)cursor;
			if (event->mask & IN_OPEN) {
				bridge->open_count++;
				client_opened(bridge);
			}
			if ((event->mask & IN_CLOSE) && bridge->open_count > 0)
				bridge->open_count--;
			cursor += sizeof(*event) + event->len;
		}
	}
	bridge->client_connected = bridge->open_count > 0;
}

static void watch_client_hangup(pty_bridge_t *bridge)
{
	struct pollfd master = {.fd = bridge->master_fd, .events = POLLIN};
	if (poll(&master, 1, 0) < 0)
		return;
	int connected = !(master.revents & POLLHUP);
	if (connected && !bridge->client_connected)
		client_opened(bridge);
	bridge->client_connected = connected;
}

static void watch_client(pty_bridge_t *bridge)
{
	if (bridge->inotify_fd >= 0)
		watch_client_events(bridge);
	else
		watch_client_hangup(bridge);
	if (!bridge->client_connected) {
		/* nobody listens: the firmware's bytes go nowhere, as on an unplugged serial line */
		bridge->to_host_start = bridge->to_host_count = 0;
	}
}

void pty_bridge_service(pty_bridge_t *bridge)
{
	if (bridge->slave_fd < 0)
		watch_client(bridge);
	read_from_host(bridge);
	feed_uart(bridge);
	write_to_host(bridge);
}

int pty_bridge_has_output(const pty_bridge_t *bridge)
{
	return bridge->to_host_count > 0;
}

void pty_bridge_on_reset(pty_bridge_t *bridge)
{
	bridge->uart_full = 0;
	bridge->last_push_cycle = bridge->avr->cycle;
}
