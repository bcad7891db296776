/* micromouse.ino: the Arduino Nano micromouse of the paper "Micromouse Robot System Using the
 * Flood-Fill and Backtracking Algorithm", with a binary protocol to the ground station.
 * Everything lives in the modules beside this file (docs/FIRMWARE.md); this file only hands
 * setup() and loop() to app.cpp. Board: Arduino Nano (ATmega328P, 16 MHz). */
#include "app.h"

void setup() { app_setup(); }

void loop() { app_loop(); }
