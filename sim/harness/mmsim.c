/* mmsim.c: runs an AVR firmware ELF (the micromouse sketch) in simavr behind a pty.
 *
 * The first line on stdout is `PTY /dev/pts/N`. Then, in the default free-running mode, the MCU
 * runs at full speed (or, with --realtime, no faster than the wall clock) until SIGINT/SIGTERM or
 * a `quit` command; in --lockstep mode it runs only when told to (`run CYCLE`, `step CYCLES`),
 * so a host process can co-simulate the physics pin by pin, deterministically.
 * Commands arrive as lines on stdin, each answered by one line on stdout (`ok ...`/`error ...`);
 * docs/SIM.md lists them. Signals: SIGUSR1 writes the statistics, SIGUSR2 resets the MCU (like
 * the DTR pulse of a Nano: the sketch restarts, the EEPROM is kept).
 * Everything the simulator library prints goes to stderr, so stdout carries only the protocol. */
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>

#include "cosim.h"
#include "eeprom_file.h"
#include "elf_symbols.h"
#include "probes.h"
#include "pty_bridge.h"

#define SERVICE_CYCLES 4000u        /* 250 us at 16 MHz: pty, signals, throttle, stack scan */
#define EEPROM_SAVE_PERIOD_S 1.0
#define SRAM_START 0x100u
#define RESET_ON_OPEN_DELAY_S 0.05  /* after a client opens the pty: its open() flushes input first */           /* ATmega328P: the first SRAM address after the I/O space */

typedef struct options_t {
	const char *elf_path;
	const char *mcu;
	uint32_t frequency_hz;
	int realtime;
	int lockstep;
	int reset_on_open;
	int quiet;
	int verbose;
	const char *eeprom_path;
	const char *stats_path;
	char debug_port;
	int debug_bit;
	double stop_after_s; /* simulated seconds; 0 = run until told to stop */
} options_t;

typedef struct harness_t harness_t;

/* an I/O module of our own, so that every reset of the MCU (ours, or the watchdog's) reaches us */
typedef struct reset_hook_t {
	avr_io_t io;
	harness_t *harness;
} reset_hook_t;

struct harness_t {
	options_t options;
	avr_t *avr;
	pty_bridge_t pty;
	probes_t probes;
	cosim_t cosim;
	eeprom_file_t eeprom;
	reset_hook_t reset_hook;
	FILE *control_out;
	int stdin_open;
	char line[4096];
	size_t line_length;
	double wall_start_s;
	avr_cycle_count_t throttle_cycle;
	double throttle_wall_s;
	double last_eeprom_check_s;
	double open_reset_due_s;    /* --reset-on-open: when to reset; 0 = nothing pending */
	uint64_t resets;
	int reset_pending_reapply;
	int mcu_stopped; /* simavr stopped the core: crashed, or slept with interrupts off */
	int quit;
};

static volatile sig_atomic_t stop_signal, reset_signal, stats_signal;
static harness_t harness; /* large (the event queue): static, and one per process anyway */
static int log_verbose;

static void on_stop_signal(int number) { stop_signal = number; }
static void on_reset_signal(int number) { (void)number; reset_signal = 1; }
static void on_stats_signal(int number) { (void)number; stats_signal = 1; }

static double wall_now_s(void)
{
	struct timespec now;
	clock_gettime(CLOCK_MONOTONIC, &now);
	return (double)now.tv_sec + (double)now.tv_nsec * 1e-9;
}

static void simavr_logger(avr_t *avr, const int level, const char *format, va_list args)
{
	(void)avr;
	if (level <= LOG_WARNING || log_verbose)
		vfprintf(stderr, format, args);
}

static void sleep_not(avr_t *avr, avr_cycle_count_t how_long)
{
	/* the core advances its cycle count over a SLEEP; pacing is ours (--realtime), not usleep's */
	(void)avr;
	(void)how_long;
}

static void usage(FILE *out)
{
	fputs("usage: mmsim ELF [--realtime] [--lockstep] [--reset-on-open] [--eeprom FILE] [--stats FILE]\n"
	      "             [--mcu NAME] [--frequency HZ] [--debug-pin B5] [--seconds S]\n"
	      "             [--quiet] [--verbose]\n", out);
}

static int parse_pin(const char *text, char *port, int *bit)
{
	if (strlen(text) != 2 || text[0] < 'B' || text[0] > 'D' || text[1] < '0' || text[1] > '7')
		return -1;
	*port = text[0];
	*bit = text[1] - '0';
	return 0;
}

static int parse_options(int argc, char **argv, options_t *options)
{
	*options = (options_t){.mcu = "atmega328p", .frequency_hz = 16000000, .debug_port = 'B', .debug_bit = 5};
	for (int i = 1; i < argc; i++) {
		const char *arg = argv[i];
		const char *value = i + 1 < argc ? argv[i + 1] : NULL;
		if (!strcmp(arg, "--realtime")) options->realtime = 1;
		else if (!strcmp(arg, "--lockstep")) options->lockstep = 1;
		else if (!strcmp(arg, "--reset-on-open")) options->reset_on_open = 1;
		else if (!strcmp(arg, "--quiet")) options->quiet = 1;
		else if (!strcmp(arg, "--verbose")) options->verbose = 1;
		else if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) { usage(stdout); exit(0); }
		else if (!strcmp(arg, "--eeprom") && value) { options->eeprom_path = value; i++; }
		else if (!strcmp(arg, "--stats") && value) { options->stats_path = value; i++; }
		else if (!strcmp(arg, "--mcu") && value) { options->mcu = value; i++; }
		else if (!strcmp(arg, "--frequency") && value) { options->frequency_hz = (uint32_t)strtoul(value, NULL, 10); i++; }
		else if (!strcmp(arg, "--seconds") && value) { options->stop_after_s = strtod(value, NULL); i++; }
		else if (!strcmp(arg, "--debug-pin") && value) {
			if (parse_pin(value, &options->debug_port, &options->debug_bit) < 0) {
				fprintf(stderr, "mmsim: --debug-pin %s: expected a port letter B..D and a bit 0..7, e.g. B5\n", value);
				return -1;
			}
			i++;
		} else if (arg[0] == '-') {
			fprintf(stderr, "mmsim: unknown or incomplete option %s\n", arg);
			usage(stderr);
			return -1;
		} else if (!options->elf_path) options->elf_path = arg;
		else { fprintf(stderr, "mmsim: unexpected argument %s\n", arg); return -1; }
	}
	if (!options->elf_path) {
		usage(stderr);
		return -1;
	}
	if (options->frequency_hz == 0) {
		fputs("mmsim: --frequency must be a positive number of Hz\n", stderr);
		return -1;
	}
	return 0;
}

/* ---------------------------------------------------------------- statistics */

/* CPU seconds this process used: on a shared machine a steadier speed measure than wall time */
static double cpu_used_s(void)
{
	struct rusage usage;
	getrusage(RUSAGE_SELF, &usage);
	return (double)usage.ru_utime.tv_sec + (double)usage.ru_utime.tv_usec * 1e-6 +
	       (double)usage.ru_stime.tv_sec + (double)usage.ru_stime.tv_usec * 1e-6;
}

static const char *mcu_state_name(const harness_t *h)
{
	if (!h->mcu_stopped)
		return "running";
	return h->avr->state == cpu_Done ? "done" : "crashed";
}

static void write_stats_json(harness_t *h, FILE *out)
{
	double wall_s = wall_now_s() - h->wall_start_s;
	double cpu_s = cpu_used_s();
	double simulated_s = (double)h->avr->cycle / (double)h->avr->frequency;
	fprintf(out, "{\"mcu\": \"%s\", \"frequency_hz\": %u, \"cycles\": %" PRIu64 ", "
	        "\"simulated_s\": %.6f, \"wall_s\": %.6f, \"sim_s_per_wall_s\": %.4f, "
	        "\"cpu_s\": %.6f, \"sim_s_per_cpu_s\": %.4f, "
	        "\"realtime\": %s, \"lockstep\": %s, \"resets\": %" PRIu64 ", \"state\": \"%s\", "
	        "\"pc\": %u, \"serial\": {\"bytes_to_host\": %" PRIu64 ", \"bytes_to_mcu\": %" PRIu64
	        ", \"bytes_dropped_to_host\": %" PRIu64 "}, ",
	        h->avr->mmcu, h->avr->frequency, (uint64_t)h->avr->cycle, simulated_s, wall_s,
	        wall_s > 0 ? simulated_s / wall_s : 0.0, cpu_s, cpu_s > 0 ? simulated_s / cpu_s : 0.0,
	        h->options.realtime ? "true" : "false",
	        h->options.lockstep ? "true" : "false", h->resets, mcu_state_name(h), h->avr->pc,
	        h->pty.bytes_to_host, h->pty.bytes_to_avr, h->pty.bytes_dropped_to_host);
	probes_write_json(&h->probes, out);
	fputc('}', out);
}

static void write_stats_file(harness_t *h)
{
	if (!h->options.stats_path)
		return;
	char temporary[PATH_MAX];
	snprintf(temporary, sizeof(temporary), "%s.tmp", h->options.stats_path);
	FILE *out = fopen(temporary, "w");
	if (!out) {
		fprintf(stderr, "mmsim: cannot write %s: %s\n", temporary, strerror(errno));
		return;
	}
	write_stats_json(h, out);
	fputc('\n', out);
	if (fclose(out) != 0 || rename(temporary, h->options.stats_path) != 0)
		fprintf(stderr, "mmsim: cannot write %s: %s\n", h->options.stats_path, strerror(errno));
}

static void write_stats_text(harness_t *h, FILE *out)
{
	double wall_s = wall_now_s() - h->wall_start_s;
	double simulated_s = (double)h->avr->cycle / (double)h->avr->frequency;
	double cpu_s = cpu_used_s();
	fprintf(out, "mmsim: %" PRIu64 " cycles = %.3f s simulated in %.3f s wall: %.2f simulated s per wall s%s; "
	        "%.3f s CPU: %.2f simulated s per CPU s\n",
	        (uint64_t)h->avr->cycle, simulated_s, wall_s, wall_s > 0 ? simulated_s / wall_s : 0.0,
	        h->options.realtime ? " (--realtime)" : "", cpu_s, cpu_s > 0 ? simulated_s / cpu_s : 0.0);
	fprintf(out, "mmsim: MCU %s, %" PRIu64 " resets, serial %" PRIu64 " bytes out, %" PRIu64 " in\n",
	        mcu_state_name(h), h->resets, h->pty.bytes_to_host, h->pty.bytes_to_avr);
	fputs("mmsim: ", out);
	probes_write_text(&h->probes, out);
}

/* ---------------------------------------------------------------- reset */

static void on_mcu_reset(avr_io_t *io)
{
	harness_t *h = ((reset_hook_t *)io)->harness;
	/* simavr has just cleared the SRAM: paint it again before the first instruction runs */
	probes_paint_stack(&h->probes);
	h->reset_pending_reapply = 1;
	h->resets++;
}

static void reset_mcu(harness_t *h)
{
	eeprom_file_save_if_changed(&h->eeprom);
	probes_scan_stack(&h->probes);
	avr_reset(h->avr);
	h->avr->state = cpu_Running;
	h->mcu_stopped = 0;
}

static void after_reset(harness_t *h)
{
	h->reset_pending_reapply = 0;
	pty_bridge_on_reset(&h->pty);
	cosim_reapply_inputs(&h->cosim);
}

/* ---------------------------------------------------------------- running */

static void service(harness_t *h)
{
	if (h->avr->data)
		pty_bridge_service(&h->pty);
	if (!h->mcu_stopped)
		probes_scan_stack(&h->probes);
	if (h->pty.client_opened) {
		h->pty.client_opened = 0;
		h->open_reset_due_s = wall_now_s() + RESET_ON_OPEN_DELAY_S;
	}
	if (h->open_reset_due_s > 0 && wall_now_s() >= h->open_reset_due_s) {
		h->open_reset_due_s = 0;
		reset_signal = 1; /* like the DTR pulse of a Nano's USB adapter */
	}
	if (reset_signal) {
		reset_signal = 0;
		if (h->avr->data)
			reset_mcu(h);
	}
	if (h->reset_pending_reapply)
		after_reset(h);
	if (stats_signal) {
		stats_signal = 0;
		write_stats_file(h);
		if (!h->options.quiet)
			write_stats_text(h, stderr);
	}
	double now_s = wall_now_s();
	if (now_s - h->last_eeprom_check_s >= EEPROM_SAVE_PERIOD_S) {
		h->last_eeprom_check_s = now_s;
		if (eeprom_file_save_if_changed(&h->eeprom) < 0)
			fprintf(stderr, "mmsim: cannot save the EEPROM to %s: %s\n", h->eeprom.path, strerror(errno));
	}
	if (h->options.realtime) {
		double ahead_s = (double)(h->avr->cycle - h->throttle_cycle) / h->avr->frequency -
		                 (now_s - h->throttle_wall_s);
		if (ahead_s > 0.001) {
			struct timespec pause = {.tv_sec = (time_t)ahead_s, .tv_nsec = (long)((ahead_s - (time_t)ahead_s) * 1e9)};
			nanosleep(&pause, NULL);
		} else if (ahead_s < -0.1) {
			/* fell behind (a slow host, a pause in lock-step): do not race to catch up */
			h->throttle_cycle = h->avr->cycle;
			h->throttle_wall_s = now_s;
		}
	}
}

/* Runs the core until `target` cycles, delivering scheduled pin events at their cycles. */
static void run_until(harness_t *h, avr_cycle_count_t target)
{
	avr_t *avr = h->avr;
	while (avr->cycle < target && !h->mcu_stopped) {
		cosim_apply_due_events(&h->cosim);
		avr_cycle_count_t limit = cosim_next_event_cycle(&h->cosim);
		if (limit > target)
			limit = target;
		while (avr->cycle < limit) {
			int state = avr_run(avr);
			if (state == cpu_Done || state == cpu_Crashed) {
				h->mcu_stopped = 1;
				fprintf(stderr, "mmsim: the MCU %s at pc=0x%04x, cycle %" PRIu64 "\n",
				        state == cpu_Done ? "went to sleep with interrupts off (stopped)" : "crashed",
				        avr->pc, (uint64_t)avr->cycle);
				break;
			}
		}
	}
	cosim_apply_due_events(&h->cosim);
}

/* Advances to `target` in service-sized chunks. Returns early on a stop request. */
static void advance(harness_t *h, avr_cycle_count_t target)
{
	while (h->avr->cycle < target && !stop_signal && !h->quit && !h->mcu_stopped) {
		avr_cycle_count_t chunk_end = h->avr->cycle + SERVICE_CYCLES;
		run_until(h, chunk_end < target ? chunk_end : target);
		service(h);
	}
}

/* ---------------------------------------------------------------- commands */

static void reply(harness_t *h, const char *format, ...)
{
	va_list args;
	va_start(args, format);
	vfprintf(h->control_out, format, args);
	va_end(args);
	fputc('\n', h->control_out);
	fflush(h->control_out);
}

static void reply_outputs(harness_t *h)
{
	if (!h->avr->data) /* simavr frees the MCU's memory when the core stops for good */
		return reply(h, "error the MCU %s at pc=0x%04x: no outputs to read", mcu_state_name(h), h->avr->pc);
	fputs("ok ", h->control_out);
	cosim_write_outputs(&h->cosim, h->control_out);
	fprintf(h->control_out, " state=%s\n", mcu_state_name(h));
	fflush(h->control_out);
}

static int parse_u64(const char *text, uint64_t *value)
{
	if (!text || !*text)
		return -1;
	char *end;
	errno = 0;
	unsigned long long parsed = strtoull(text, &end, 0);
	if (errno || *end || text[0] == '-')
		return -1;
	*value = parsed;
	return 0;
}

static void run_command(harness_t *h, char *line)
{
	char *words[8] = {0};
	int count = 0;
	for (char *word = strtok(line, " \t\r"); word && count < 8; word = strtok(NULL, " \t\r"))
		words[count++] = word;
	if (count == 0)
		return;
	const char *name = words[0];
	uint64_t a = 0, b = 0, c = 0;
	if (!strcmp(name, "run") || !strcmp(name, "step")) {
		if (count != 2 || parse_u64(words[1], &a) < 0)
			return reply(h, "error %s: expected one cycle count, got '%s'", name, count > 1 ? words[1] : "");
		if (!h->options.lockstep)
			return reply(h, "error %s: only in --lockstep mode (the MCU runs freely)", name);
		advance(h, !strcmp(name, "run") ? a : h->avr->cycle + a);
		if (h->mcu_stopped)
			return reply(h, "error the MCU %s at pc=0x%04x, cycle %" PRIu64, mcu_state_name(h), h->avr->pc,
			             (uint64_t)h->avr->cycle);
		return reply_outputs(h);
	}
	if (!strcmp(name, "outputs"))
		return reply_outputs(h);
	if (!strcmp(name, "adc")) {
		if ((count != 3 && count != 4) || parse_u64(words[1], &a) < 0 || parse_u64(words[2], &b) < 0 ||
		    (count == 4 && parse_u64(words[3], &c) < 0))
			return reply(h, "error adc: expected 'adc CHANNEL OFF_MV [ON_MV]'");
		if (count == 3)
			c = b;
		if (a >= COSIM_ADC_CHANNELS || b > 100000 || c > 100000)
			return reply(h, "error adc: channel %" PRIu64 " or voltage out of range (channels 0..7, mV 0..100000)", a);
		cosim_set_adc_mv(&h->cosim, (int)a, (uint32_t)b, (uint32_t)c);
		return reply(h, "ok");
	}
	if (!strcmp(name, "emitter")) {
		char port = 0;
		int bit = 0;
		if (count != 3 || parse_u64(words[1], &a) < 0 ||
		    (strcmp(words[2], "none") && parse_pin(words[2], &port, &bit) < 0))
			return reply(h, "error emitter: expected 'emitter CHANNEL PIN' with PIN like C4, or 'none'");
		if (cosim_set_emitter(&h->cosim, (int)a, port, bit) < 0)
			return reply(h, "error emitter: channel %" PRIu64 " out of range 0..7, or too many emitter pins", a);
		return reply(h, "ok");
	}
	if (!strcmp(name, "pin")) {
		char port;
		int bit;
		if ((count != 3 && count != 4) || parse_pin(words[1], &port, &bit) < 0 || parse_u64(words[2], &a) < 0 ||
		    a > 1 || (count == 4 && parse_u64(words[3], &b) < 0))
			return reply(h, "error pin: expected 'pin PIN LEVEL [CYCLE]' with PIN like D2, LEVEL 0 or 1");
		if (count == 3)
			b = h->avr->cycle;
		if (cosim_schedule_pin(&h->cosim, b, port, bit, (int)a) < 0)
			return reply(h, "error pin: the event queue is full (%d events): run the MCU first", COSIM_MAX_EVENTS);
		if (!h->options.lockstep)
			cosim_apply_due_events(&h->cosim);
		return reply(h, "ok");
	}
	if (!strcmp(name, "reset")) {
		if (!h->avr->data)
			return reply(h, "error reset: simavr released the stopped MCU; start the harness again");
		reset_mcu(h);
		after_reset(h);
		return reply(h, "ok cycle=%" PRIu64 " resets=%" PRIu64, (uint64_t)h->avr->cycle, h->resets);
	}
	if (!strcmp(name, "stats")) {
		if (!h->mcu_stopped)
			probes_scan_stack(&h->probes);
		fputs("ok ", h->control_out);
		write_stats_json(h, h->control_out);
		fputc('\n', h->control_out);
		fflush(h->control_out);
		return;
	}
	if (!strcmp(name, "eeprom-save")) {
		if (eeprom_file_save_if_changed(&h->eeprom) < 0)
			return reply(h, "error eeprom-save: %s: %s", h->eeprom.path, strerror(errno));
		return reply(h, "ok");
	}
	if (!strcmp(name, "quit")) {
		h->quit = 1;
		return reply(h, "ok");
	}
	reply(h, "error unknown command '%s' (known: run step outputs adc emitter pin reset stats eeprom-save quit)", name);
}

/* Reads what stdin has (waiting at most timeout_ms) and runs every complete line. */
static void read_commands(harness_t *h, int timeout_ms)
{
	if (!h->stdin_open) {
		if (timeout_ms > 0)
			poll(NULL, 0, timeout_ms); /* nothing to read: just wait */
		return;
	}
	struct pollfd fds[2] = {{.fd = STDIN_FILENO, .events = POLLIN}, {.fd = h->pty.master_fd, .events = POLLOUT}};
	int nfds = pty_bridge_has_output(&h->pty) ? 2 : 1;
	if (poll(fds, nfds, timeout_ms) <= 0)
		return;
	if (nfds == 2 && (fds[1].revents & POLLOUT))
		pty_bridge_service(&h->pty);
	if (!(fds[0].revents & (POLLIN | POLLHUP | POLLERR)))
		return;
	ssize_t got = read(STDIN_FILENO, h->line + h->line_length, sizeof(h->line) - 1 - h->line_length);
	if (got <= 0) {
		if (got < 0 && errno == EINTR)
			return;
		h->stdin_open = 0; /* EOF: in lock-step the controller is gone, so stop */
		if (h->options.lockstep)
			h->quit = 1;
		return;
	}
	h->line_length += (size_t)got;
	char *start = h->line;
	char *newline;
	while (!h->quit && (newline = memchr(start, '\n', h->line_length - (size_t)(start - h->line)))) {
		*newline = '\0';
		run_command(h, start);
		start = newline + 1;
	}
	h->line_length -= (size_t)(start - h->line);
	memmove(h->line, start, h->line_length);
	if (h->line_length == sizeof(h->line) - 1) {
		h->line_length = 0;
		reply(h, "error command line longer than %zu bytes", sizeof(h->line) - 1);
	}
}

/* ---------------------------------------------------------------- setup */

static int load_firmware(harness_t *h)
{
	options_t *o = &h->options;
	static elf_firmware_t firmware;
	memset(&firmware, 0, sizeof(firmware));
	if (access(o->elf_path, R_OK) != 0) {
		fprintf(stderr, "mmsim: %s: cannot read the firmware: %s\n", o->elf_path, strerror(errno));
		return -1;
	}
	if (elf_read_firmware(o->elf_path, &firmware) != 0) {
		fprintf(stderr, "mmsim: %s: not an AVR ELF file simavr can load\n", o->elf_path);
		return -1;
	}
	const char *mcu = firmware.mmcu[0] ? firmware.mmcu : o->mcu;
	h->avr = avr_make_mcu_by_name(mcu);
	if (!h->avr) {
		fprintf(stderr, "mmsim: simavr does not know the MCU '%s'\n", mcu);
		return -1;
	}
	avr_init(h->avr);
	firmware.frequency = o->frequency_hz;
	firmware.vcc = firmware.avcc = firmware.aref = 5000; /* or every ADC read is 0 */
	avr_load_firmware(h->avr, &firmware);
	h->avr->frequency = o->frequency_hz;
	h->avr->vcc = h->avr->avcc = h->avr->aref = 5000;
	h->avr->sleep = sleep_not;
	h->avr->log = o->verbose ? LOG_TRACE : LOG_WARNING;

	uint32_t static_end = 0;
	if (elf_symbol_value(o->elf_path, "_end", &static_end) != 0 &&
	    elf_symbol_value(o->elf_path, "__bss_end", &static_end) != 0) {
		static_end = SRAM_START + firmware.datasize + firmware.bsssize;
		fprintf(stderr, "mmsim: %s has no _end symbol; assuming static data ends at 0x%04x\n", o->elf_path, static_end);
	}
	static_end &= 0xFFFF; /* data-space symbols carry the 0x800000 offset of avr-ld */
	if (static_end < SRAM_START || static_end > h->avr->ramend) {
		fprintf(stderr, "mmsim: %s: static data end 0x%04x is outside the SRAM\n", o->elf_path, static_end);
		return -1;
	}
	probes_init(&h->probes, h->avr, o->debug_port, o->debug_bit, (uint16_t)static_end);
	probes_paint_stack(&h->probes);
	h->reset_hook.io.kind = "mmsim-reset-hook";
	h->reset_hook.io.reset = on_mcu_reset;
	h->reset_hook.harness = h;
	avr_register_io(h->avr, &h->reset_hook.io);
	return 0;
}

static void install_signals(void)
{
	struct sigaction action = {0};
	sigemptyset(&action.sa_mask);
	action.sa_handler = on_stop_signal; /* no SA_RESTART: a blocked poll() returns at once */
	sigaction(SIGINT, &action, NULL);
	sigaction(SIGTERM, &action, NULL);
	sigaction(SIGHUP, &action, NULL);
	action.sa_handler = on_reset_signal;
	sigaction(SIGUSR2, &action, NULL);
	action.sa_handler = on_stats_signal;
	sigaction(SIGUSR1, &action, NULL);
	signal(SIGPIPE, SIG_IGN);
}

int main(int argc, char **argv)
{
	harness_t *h = &harness;
	/* end with whoever started us, even when it was killed outright (a test runner's kill):
	 * a simulator left running would eat a core */
	prctl(PR_SET_PDEATHSIG, SIGTERM);
	if (getppid() == 1)
		return 1;
	if (parse_options(argc, argv, &h->options) < 0)
		return 2;
	log_verbose = h->options.verbose;

	/* stdout carries the protocol only: give the library's printf()s stderr instead */
	int protocol_fd = dup(STDOUT_FILENO);
	if (protocol_fd < 0 || dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
		perror("mmsim: dup");
		return 1;
	}
	h->control_out = fdopen(protocol_fd, "w");
	avr_global_logger_set(simavr_logger);

	if (load_firmware(h) < 0)
		return 1;
	char error[512];
	if (eeprom_file_open(&h->eeprom, h->avr, h->options.eeprom_path, error, sizeof(error)) < 0) {
		fprintf(stderr, "mmsim: --eeprom: %s\n", error);
		return 1;
	}
	cosim_init(&h->cosim, h->avr);
	/* the pin map of docs/SIM.md: side sensors (0, 3) follow the side emitters on A4 = PC4,
	 * front sensors (1, 2) the front emitters on A5 = PC5 */
	cosim_set_emitter(&h->cosim, 0, 'C', 4);
	cosim_set_emitter(&h->cosim, 3, 'C', 4);
	cosim_set_emitter(&h->cosim, 1, 'C', 5);
	cosim_set_emitter(&h->cosim, 2, 'C', 5);
	if (pty_bridge_open(&h->pty, h->avr, '0', h->options.reset_on_open) < 0) {
		fprintf(stderr, "mmsim: cannot open a pty for USART0: %s\n", strerror(errno));
		return 1;
	}
	install_signals();
	fprintf(h->control_out, "PTY %s\n", h->pty.slave_name);
	fflush(h->control_out);

	h->stdin_open = 1;
	h->wall_start_s = h->throttle_wall_s = h->last_eeprom_check_s = wall_now_s();
	avr_cycle_count_t stop_cycle = h->options.stop_after_s > 0
	        ? (avr_cycle_count_t)(h->options.stop_after_s * h->options.frequency_hz) : UINT64_MAX;
	while (!stop_signal && !h->quit) {
		if (h->options.lockstep) {
			read_commands(h, 100);
			service(h);
			continue;
		}
		if (h->mcu_stopped) {
			fprintf(stderr, "mmsim: the simulation cannot continue\n");
			break;
		}
		if (h->options.reset_on_open && (!h->pty.client_connected || h->open_reset_due_s > 0)) {
			/* held in reset while no client has the pty open, and for a moment after one opens
			 * it (its open() flushes input): then the sketch starts from reset, as a Nano does
			 * after the DTR pulse, and the client sees its output from the first byte */
			service(h);
			read_commands(h, 1);
			continue;
		}
		avr_cycle_count_t target = h->avr->cycle + 16 * SERVICE_CYCLES;
		advance(h, target < stop_cycle ? target : stop_cycle);
		if (h->avr->cycle >= stop_cycle)
			break;
		read_commands(h, 0);
	}

	if (!h->mcu_stopped)
		probes_scan_stack(&h->probes);
	if (h->avr->data)
		pty_bridge_service(&h->pty);
	if (eeprom_file_save_if_changed(&h->eeprom) < 0)
		fprintf(stderr, "mmsim: cannot save the EEPROM to %s: %s\n", h->eeprom.path, strerror(errno));
	write_stats_file(h);
	if (!h->options.quiet)
		write_stats_text(h, stderr);
	fclose(h->control_out);
	return h->mcu_stopped && !h->options.lockstep ? 3 : 0;
}
