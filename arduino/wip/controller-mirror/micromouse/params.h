/* params.h: the board parameters (protocol/schema.py PARAMS, PARAM_TABLE in the generated
 * header): values in RAM as f32, range/NaN checks, defaults, and the EEPROM record with a layout
 * version, the schema hash and a CRC (defaults restored when any of them does not match). Also
 * the boot counter. EEPROM layout: docs/FIRMWARE.md. */
#ifndef MICROMOUSE_PARAMS_H
#define MICROMOUSE_PARAMS_H

#include <stdint.h>
#include "protocol_generated.h"

#define EEPROM_BOOT_ADDRESS 0      /* boot_count u16 LE, then its complement u16 */
#define EEPROM_SETTINGS_ADDRESS 16 /* the settings record */
#define EEPROM_SETTINGS_MAGIC 0x4D4DU /* "MM" */
#define EEPROM_SETTINGS_LAYOUT 1
/* magic u16, layout u8, count u8, schema hash u32, PARAM_COUNT x f32, crc16 */
#define EEPROM_SETTINGS_BYTES (8 + 4 * PARAM_COUNT + 2)

/* Loaded by params_init: */
#define PARAMS_FROM_EEPROM 0
#define PARAMS_DEFAULTS_RESTORED 1 /* the record was missing, stale or corrupt */

extern float param_values[PARAM_COUNT];

static inline float param_value(uint8_t index) { return param_values[index]; }
/* Load from EEPROM (PARAMS_FROM_EEPROM) or restore and save the defaults. */
uint8_t params_init();
void params_reset_defaults();
/* Check and set one value: RESULT_OK, RESULT_UNKNOWN_PARAM, RESULT_NOT_A_NUMBER or
 * RESULT_OUT_OF_RANGE (nothing changes then). Integer types are rounded. */
uint8_t param_set(uint8_t index, float value);
/* Write all values (RESULT_OK, or RESULT_EEPROM_ERROR when the read-back differs). */
uint8_t params_save();
/* Read and check the EEPROM record into RAM; false (and RAM untouched) when it is invalid. */
bool params_load();
/* Increment the boot counter in EEPROM; returns the new count. */
uint16_t boot_count_increment();

#endif /* MICROMOUSE_PARAMS_H */
