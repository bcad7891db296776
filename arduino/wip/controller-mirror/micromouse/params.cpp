/* params.cpp: see params.h. This file holds the parameter table (PROTOCOL_GENERATED_TABLES). */
#define PROTOCOL_GENERATED_TABLES 1
#include "params.h"
#include <math.h>
#include <string.h>
#include "board.h"
#include "frame_codec.h"

float param_values[PARAM_COUNT];

static float default_of(uint8_t index) {
  ParamInfo info;
  param_info(index, &info);
  return info.default_value;
}

void params_reset_defaults() {
  for (uint8_t i = 0; i < PARAM_COUNT; i++) param_values[i] = default_of(i);
}

static bool value_is_valid(uint8_t index, float value, uint8_t *result) {
  ParamInfo info;
  param_info(index, &info);
  if (isnan(value) || isinf(value)) { *result = RESULT_NOT_A_NUMBER; return false; }
  if (value < info.min_value || value > info.max_value) { *result = RESULT_OUT_OF_RANGE; return false; }
  *result = RESULT_OK;
  return true;
}

uint8_t param_set(uint8_t index, float value) {
  if (index >= PARAM_COUNT) return RESULT_UNKNOWN_PARAM;
  uint8_t result;
  if (!value_is_valid(index, value, &result)) return result;
  ParamInfo info;
  param_info(index, &info);
  if (info.type != PARAM_TYPE_F32) { /* like Python's round(): halves go to the even integer */
    float rounded = roundf(value);
    if (fabsf(value - truncf(value)) == 0.5f) rounded = 2.0f * roundf(value * 0.5f);
    value = rounded;
  }
  param_values[index] = value;
  return RESULT_OK;
}

/* ---- EEPROM record ---- */

static bool record_is_valid();

static void put_bytes(uint16_t address, const uint8_t *data, uint8_t length, uint16_t *crc) {
  for (uint8_t i = 0; i < length; i++) {
    board_eeprom_write((uint16_t)(address + i), data[i]);
    *crc = crc16_update(*crc, data[i]);
  }
}

static void record_header(uint8_t *header) {
  pg_put_u16(header, EEPROM_SETTINGS_MAGIC);
  header[2] = EEPROM_SETTINGS_LAYOUT;
  header[3] = PARAM_COUNT;
  pg_put_u32(header + 4, SCHEMA_HASH);
}

uint8_t params_save() {
  uint8_t header[8];
  record_header(header);
  uint16_t crc = 0xFFFF, address = EEPROM_SETTINGS_ADDRESS;
  put_bytes(address, header, 8, &crc);
  address += 8;
  for (uint8_t i = 0; i < PARAM_COUNT; i++, address += 4) {
    uint8_t bytes[4];
    pg_put_f32(bytes, param_values[i]);
    put_bytes(address, bytes, 4, &crc);
  }
  uint8_t crc_bytes[2] = {(uint8_t)crc, (uint8_t)(crc >> 8)};
  uint16_t unused = 0;
  put_bytes(address, crc_bytes, 2, &unused);
  /* verify: the record checks out and holds exactly the values in RAM */
  if (!record_is_valid()) return RESULT_EEPROM_ERROR;
  address = EEPROM_SETTINGS_ADDRESS + 8;
  for (uint8_t i = 0; i < PARAM_COUNT; i++, address += 4) {
    uint8_t bytes[4];
    pg_put_f32(bytes, param_values[i]);
    for (uint8_t k = 0; k < 4; k++)
      if (board_eeprom_read((uint16_t)(address + k)) != bytes[k]) return RESULT_EEPROM_ERROR;
  }
  return RESULT_OK;
}

static float stored_value(uint8_t index) {
  uint8_t bytes[4];
  uint16_t address = (uint16_t)(EEPROM_SETTINGS_ADDRESS + 8 + 4 * index);
  for (uint8_t k = 0; k < 4; k++) bytes[k] = board_eeprom_read((uint16_t)(address + k));
  return pg_get_f32(bytes);
}

/* Header, CRC and every value's range: the record can be used as it is. */
static bool record_is_valid() {
  uint8_t expected[8];
  record_header(expected);
  uint16_t crc = 0xFFFF, address = EEPROM_SETTINGS_ADDRESS;
  for (uint8_t i = 0; i < 8; i++) {
    uint8_t byte = board_eeprom_read(address++);
    if (byte != expected[i]) return false;
    crc = crc16_update(crc, byte);
  }
  for (uint16_t i = 0; i < 4u * PARAM_COUNT; i++) crc = crc16_update(crc, board_eeprom_read(address++));
  uint16_t stored = (uint16_t)(board_eeprom_read(address) | (board_eeprom_read((uint16_t)(address + 1)) << 8));
  if (stored != crc) return false;
  for (uint8_t i = 0; i < PARAM_COUNT; i++) {
    uint8_t result;
    if (!value_is_valid(i, stored_value(i), &result)) return false;
  }
  return true;
}

bool params_load() {
  if (!record_is_valid()) return false;
  for (uint8_t i = 0; i < PARAM_COUNT; i++) param_values[i] = stored_value(i);
  return true;
}

uint8_t params_init() {
  if (params_load()) return PARAMS_FROM_EEPROM;
  params_reset_defaults();
  params_save();
  return PARAMS_DEFAULTS_RESTORED;
}

uint16_t boot_count_increment() {
  uint16_t count = (uint16_t)(board_eeprom_read(EEPROM_BOOT_ADDRESS) |
                              (board_eeprom_read(EEPROM_BOOT_ADDRESS + 1) << 8));
  uint16_t check = (uint16_t)(board_eeprom_read(EEPROM_BOOT_ADDRESS + 2) |
                              (board_eeprom_read(EEPROM_BOOT_ADDRESS + 3) << 8));
  if ((uint16_t)~count != check) count = 0; /* never written, or torn: start again */
  count++;
  uint16_t complement = (uint16_t)~count;
  board_eeprom_write(EEPROM_BOOT_ADDRESS, (uint8_t)count);
  board_eeprom_write(EEPROM_BOOT_ADDRESS + 1, (uint8_t)(count >> 8));
  board_eeprom_write(EEPROM_BOOT_ADDRESS + 2, (uint8_t)complement);
  board_eeprom_write(EEPROM_BOOT_ADDRESS + 3, (uint8_t)(complement >> 8));
  return count;
}
