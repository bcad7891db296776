/* params.h: the board parameters (protocol/schema.py PARAMS, the tables in the generated
 * header): values in RAM by their schema type (f32, or the integer types as integers: 122 B
 * instead of 42 x f32), range/NaN checks, defaults, and the EEPROM record (a byte copy of the
 * storage) with a layout version, the schema hash and a CRC (defaults restored when any of them
 * does not match). Also the boot counter. EEPROM layout: docs/FIRMWARE.md. */
#ifndef MICROMOUSE_PARAMS_H
#define MICROMOUSE_PARAMS_H

#include <stdint.h>
#include "protocol_generated.h"

#define EEPROM_BOOT_ADDRESS 0      /* boot_count u16 LE, then its complement u16 */
#define EEPROM_SETTINGS_ADDRESS 16 /* the settings record */
#define EEPROM_SETTINGS_MAGIC 0x4D4DU /* "MM" */
#define EEPROM_SETTINGS_LAYOUT 2 /* 1 was every value as f32 */
/* magic u16, layout u8, count u8, schema hash u32, the storage (PARAM_STORAGE_BYTES), crc16 */
#define EEPROM_SETTINGS_HEADER_BYTES 8
#define EEPROM_SETTINGS_BYTES (EEPROM_SETTINGS_HEADER_BYTES + PARAM_STORAGE_BYTES + 2)

/* Loaded by params_init: */
#define PARAMS_FROM_EEPROM 0
#define PARAMS_DEFAULTS_RESTORED 1 /* the record was missing, stale or corrupt */

/* The value in force, as the f32 the controller uses (integer types converted exactly).
 * Out of line: a call is 4-6 B of flash where the inline f32 load was 16 B, at ~100 sites. */
float param_value(uint8_t index);
/* An integer parameter's value (U8 or U16; I16 as its 16-bit two's complement): for U8/U16
 * the same as (uint16_t)param_value(index), without the two float conversions. Integer
 * parameters only (suggested for the (uint8_t)/(uint16_t)param_value(...) call sites). */
uint16_t param_whole(uint8_t index);
/* Load from EEPROM (PARAMS_FROM_EEPROM) or restore and save the defaults. */
uint8_t params_init();
void params_reset_defaults();
/* Check and set one value: RESULT_OK, RESULT_UNKNOWN_PARAM, RESULT_NOT_A_NUMBER or
 * RESULT_OUT_OF_RANGE (nothing changes then). Integer types are rounded. */
uint8_t param_set(uint8_t index, float value);
/* Write all values (RESULT_OK, or RESULT_EEPROM_ERROR when the read-back differs). */
uint8_t params_save();
/* Read the EEPROM record into RAM and check it; false when it is invalid (RAM then holds part
 * of it or all of it: params_init restores the defaults). */
bool params_load();
/* Increment the boot counter in EEPROM; returns the new count. */
uint16_t boot_count_increment();

#endif /* MICROMOUSE_PARAMS_H */
