/* arduino_tick.cpp: a sketch on the Arduino core, shaped like the firmware's main loop, for the
 * harness's speed figure and for tests that the core's Serial, attachInterrupt, analogRead and
 * analogWrite work under simavr. Pins follow docs/SIM.md.
 *
 * setup(): Serial at 115200, "HELLO" on boot, the left encoder on INT0 (CHANGE).
 * loop(): echoes serial bytes; every 2 ms a control tick (measured region 1 on D13):
 * the four IR channels read with their emitter off and on, the left motor PWM (D9) set to
 * (on - off) / 4 of channel 0, AIN1 high; every 250 ticks "T <encoder count> <ch0 off> <ch0 on>". */
#include <Arduino.h>

static const uint8_t EMITTER_OF_CHANNEL[4] = {18, 19, 19, 18};  /* A4 side, A5 front */
static volatile long encoder_left;
static int ir_off[4], ir_on[4];

static void on_encoder_left()
{
	encoder_left += digitalRead(2) != digitalRead(4) ? 1 : -1;
}

static void control_tick()
{
	for (uint8_t channel = 0; channel < 4; channel++) {
		uint8_t emitter = EMITTER_OF_CHANNEL[channel];
		ir_off[channel] = analogRead(channel);
		digitalWrite(emitter, HIGH);
		delayMicroseconds(20);
		ir_on[channel] = analogRead(channel);
		digitalWrite(emitter, LOW);
	}
	int drive = (ir_on[0] - ir_off[0]) / 4;
	analogWrite(9, constrain(drive, 0, 255));
}

void setup()
{
	Serial.begin(115200);
	pinMode(13, OUTPUT);
	pinMode(18, OUTPUT);
	pinMode(19, OUTPUT);
	pinMode(6, OUTPUT);
	pinMode(9, OUTPUT);
	digitalWrite(6, HIGH);
	pinMode(2, INPUT);
	pinMode(4, INPUT);
	attachInterrupt(digitalPinToInterrupt(2), on_encoder_left, CHANGE);
	Serial.println("HELLO");
}

void loop()
{
	static unsigned long last_tick_ms;
	static unsigned ticks;
	while (Serial.available())
		Serial.write(Serial.read());
	unsigned long now_ms = millis();
	if (now_ms - last_tick_ms >= 2) {
		last_tick_ms = now_ms;
		GPIOR0 = 1;
		PORTB |= _BV(PB5);
		control_tick();
		PORTB &= ~_BV(PB5);
		if (++ticks % 250 == 0) {
			noInterrupts();
			long count = encoder_left;
			interrupts();
			Serial.print("T ");
			Serial.print(count);
			Serial.print(' ');
			Serial.print(ir_off[0]);
			Serial.print(' ');
			Serial.println(ir_on[0]);
		}
	}
}
