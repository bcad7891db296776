/* testsketch.c: a tiny ATmega328P program (avr-libc, no Arduino core) that exercises every
 * feature of the simavr harness, for tests/test_sim_*.py. It uses the pin map of docs/SIM.md.
 *
 * At boot it prints "BOOT <eeprom byte 0>\n". Serial commands (115200 baud, one byte each):
 *   'M'          -> two measured regions on the debug pin D13 (GPIOR0 = 7: a 300-cycle loop,
 *                   GPIOR0 = 8: empty), interrupts off; replies "M\n"
 *   'I'          -> ADC channels 0..3 read with their emitter (A4 for 0/3, A5 for 1/2) off then
 *                   on, and channel 7 twice; replies "I <ch> <off> <on>\n" for each
 *   'C'          -> "C <left> <right>\n", the encoder counts (x2 decoding on INT0/INT1, D4/D5 = B)
 *   'P' a b d    -> OCR1A = a (PWMA, D9), OCR1B = b (PWMB, D10), d bits 0..4 = AIN1 AIN2 BIN1
 *                   BIN2 STBY; replies "P\n"
 *   'Z'          -> like analogWrite(9, 255): OC1A disconnected, D9 driven high; replies "Z\n"
 *   'W' v        -> EEPROM byte 0 = v; replies "W\n"
 *   'R'          -> "R <eeprom byte 0>\n"
 *   'D'          -> recursion that uses about 400 bytes of stack; replies "D\n"
 *   'X'          -> replies "X\n", then hangs with the watchdog armed (15 ms): a watchdog reset
 *   anything else is echoed back unchanged.
 */
#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>

static volatile int16_t encoder_left, encoder_right;
static volatile uint8_t rx_ring[64];
static volatile uint8_t rx_head, rx_tail;

ISR(USART_RX_vect)
{
	uint8_t byte = UDR0;
	uint8_t next = (uint8_t)((rx_head + 1) & 63);
	if (next != rx_tail) {
		rx_ring[rx_head] = byte;
		rx_head = next;
	}
}

ISR(INT0_vect)
{
	uint8_t pins = PIND;
	uint8_t a = (pins >> PD2) & 1, b = (pins >> PD4) & 1;
	encoder_left += a != b ? 1 : -1;
}

ISR(INT1_vect)
{
	uint8_t pins = PIND;
	uint8_t a = (pins >> PD3) & 1, b = (pins >> PD5) & 1;
	encoder_right += a != b ? 1 : -1;
}

static uint8_t read_byte(void)
{
	while (rx_head == rx_tail) {
	}
	uint8_t byte = rx_ring[rx_tail];
	rx_tail = (uint8_t)((rx_tail + 1) & 63);
	return byte;
}

static void write_byte(uint8_t byte)
{
	while (!(UCSR0A & _BV(UDRE0))) {
	}
	UDR0 = byte;
}

static void write_text(const char *text)
{
	while (*text)
		write_byte((uint8_t)*text++);
}

static void write_number(int32_t value)
{
	char digits[12];
	uint8_t count = 0;
	if (value < 0) {
		write_byte('-');
		value = -value;
	}
	do {
		digits[count++] = (char)('0' + value % 10);
		value /= 10;
	} while (value);
	while (count)
		write_byte((uint8_t)digits[--count]);
}

static uint16_t read_adc(uint8_t channel)
{
	ADMUX = _BV(REFS0) | channel; /* AVcc reference */
	ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
	while (ADCSRA & _BV(ADSC)) {
	}
	return ADC;
}

static void measure_regions(void)
{
	cli();
	GPIOR0 = 7;
	PORTB |= _BV(PB5);
	/* 300 cycles: ldi (1) + 100 x dec (1) + 99 x brne taken (2) + brne not taken (1) */
	__asm__ __volatile__("ldi r24, 100\n1: dec r24\nbrne 1b\n" ::: "r24");
	PORTB &= ~_BV(PB5);
	GPIOR0 = 8;
	PORTB |= _BV(PB5);
	PORTB &= ~_BV(PB5);
	sei();
}

static void report_adc(void)
{
	static const uint8_t channels[5] = {0, 1, 2, 3, 7};
	for (uint8_t i = 0; i < 5; i++) {
		uint8_t channel = channels[i];
		uint8_t emitter = channel == 0 || channel == 3 ? _BV(PC4) : channel < 3 ? _BV(PC5) : 0;
		PORTC &= (uint8_t)~(_BV(PC4) | _BV(PC5));
		uint16_t off = read_adc(channel);
		PORTC |= emitter;
		uint16_t on = read_adc(channel);
		PORTC &= (uint8_t)~emitter;
		write_text("I ");
		write_number(channel);
		write_byte(' ');
		write_number(off);
		write_byte(' ');
		write_number(on);
		write_byte('\n');
	}
}

static void set_motor_pins(uint8_t bits)
{
	PORTD = (uint8_t)((PORTD & ~(_BV(PD6) | _BV(PD7))) | ((bits & 1) << PD6) | (((bits >> 1) & 1) << PD7));
	PORTB = (uint8_t)((PORTB & ~(_BV(PB0) | _BV(PB3) | _BV(PB4))) | (((bits >> 2) & 1) << PB0) |
	                  (((bits >> 3) & 1) << PB3) | (((bits >> 4) & 1) << PB4));
}

static uint8_t deep_stack(uint8_t depth)
{
	volatile uint8_t frame[16];
	for (uint8_t i = 0; i < sizeof(frame); i++)
		frame[i] = (uint8_t)(depth + i);
	return depth ? (uint8_t)(frame[depth & 15] + deep_stack((uint8_t)(depth - 1))) : frame[0];
}

int main(void)
{
	MCUSR = 0; /* a watchdog reset leaves the watchdog armed: disarm it first (the bootloader's job) */
	wdt_disable();
	UCSR0A = _BV(U2X0);
	UBRR0 = 16; /* 115200 baud at 16 MHz with U2X */
	UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
	UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);

	DDRB = _BV(PB0) | _BV(PB1) | _BV(PB2) | _BV(PB3) | _BV(PB4) | _BV(PB5);
	DDRC = _BV(PC4) | _BV(PC5);
	DDRD = _BV(PD6) | _BV(PD7);
	TCCR1A = _BV(COM1A1) | _BV(COM1B1) | _BV(WGM10); /* 8-bit phase-correct PWM, like Arduino */
	TCCR1B = _BV(CS11) | _BV(CS10);
	EICRA = _BV(ISC10) | _BV(ISC00); /* INT0/INT1 on any change (never the slow low-level mode) */
	EIMSK = _BV(INT1) | _BV(INT0);
	sei();

	write_text("BOOT ");
	write_number(eeprom_read_byte((const uint8_t *)0));
	write_byte('\n');

	for (;;) {
		uint8_t command = read_byte();
		switch (command) {
		case 'M':
			measure_regions();
			write_text("M\n");
			break;
		case 'I':
			report_adc();
			break;
		case 'C': {
			cli();
			int16_t left = encoder_left, right = encoder_right;
			sei();
			write_text("C ");
			write_number(left);
			write_byte(' ');
			write_number(right);
			write_byte('\n');
			break;
		}
		case 'P': {
			uint8_t a = read_byte(), b = read_byte(), bits = read_byte();
			TCCR1A |= _BV(COM1A1) | _BV(COM1B1);
			OCR1A = a;
			OCR1B = b;
			set_motor_pins(bits);
			write_text("P\n");
			break;
		}
		case 'Z':
			TCCR1A &= (uint8_t)~_BV(COM1A1);
			PORTB |= _BV(PB1);
			write_text("Z\n");
			break;
		case 'W':
			eeprom_write_byte((uint8_t *)0, read_byte());
			write_text("W\n");
			break;
		case 'R':
			write_text("R ");
			write_number(eeprom_read_byte((const uint8_t *)0));
			write_byte('\n');
			break;
		case 'D':
			GPIOR1 = deep_stack(20);
			write_text("D\n");
			break;
		case 'X':
			write_text("X\n");
			while (!(UCSR0A & _BV(TXC0))) {
			}
			wdt_enable(WDTO_15MS);
			for (;;) {
			}
		default:
			write_byte(command);
			break;
		}
	}
}
