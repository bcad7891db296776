/* fixed_point.cpp: see fixed_point.h. */
#include "fixed_point.h"

#define F32_MANTISSA_BITS 23
#define F32_EXPONENT_BIAS 127

int32_t fixed_from_f32_bits(uint32_t bits, uint8_t frac_bits) {
  uint8_t biased = (uint8_t)(bits >> F32_MANTISSA_BITS);
  uint32_t mantissa = bits & 0x7FFFFFUL;
  if (biased) mantissa |= 0x800000UL; /* the implicit 1 (0: a denormal, exponent as for 1) */
  else biased = 1;
  /* value * 2^frac = mantissa * 2^(biased - bias - 23 + frac) */
  int16_t shift = (int16_t)((int16_t)biased - F32_EXPONENT_BIAS - F32_MANTISSA_BITS + frac_bits);
  uint32_t magnitude;
  if (shift >= 0) {
    magnitude = shift > 7 ? 0x7FFFFFFFUL : mantissa << shift; /* > 7: outside an int32 */
  } else if (shift < -25) {
    magnitude = 0; /* below a quarter of the last bit */
  } else {
    uint8_t s = (uint8_t)-shift;
    magnitude = mantissa >> s;
    uint32_t rest = mantissa & ((1UL << s) - 1);
    uint32_t half = 1UL << (s - 1);
    if (rest > half || (rest == half && (magnitude & 1))) magnitude++;
  }
  return (bits >> 31) ? wrap_neg((int32_t)magnitude) : (int32_t)magnitude;
}

uint32_t f32_bits_from_fixed(int32_t value, uint8_t frac_bits) {
  if (value == 0) return 0;
  uint32_t sign = value < 0 ? 0x80000000UL : 0;
  uint32_t magnitude = value < 0 ? 0UL - (uint32_t)value : (uint32_t)value;
  int16_t top = 31; /* the highest set bit: whole bytes first (a byte shift is moves on the AVR) */
  while (!(magnitude & 0xFF000000UL)) {
    magnitude <<= 8;
    top -= 8;
  }
  while (!(magnitude & 0x80000000UL)) {
    magnitude <<= 1;
    top--;
  }
  /* magnitude now has its top bit at 31: keep 24 bits, round the 8 below, halves to even */
  uint32_t mantissa = magnitude >> 8;
  uint8_t rest = (uint8_t)magnitude;
  if (rest > 0x80 || (rest == 0x80 && (mantissa & 1))) mantissa++;
  if (mantissa == 0x1000000UL) { /* rounded up to the next power of two */
    mantissa >>= 1;
    top++;
  }
  uint32_t exponent = (uint32_t)(top - frac_bits + F32_EXPONENT_BIAS);
  return sign | (exponent << F32_MANTISSA_BITS) | (mantissa & 0x7FFFFFUL);
}

int32_t f32_bits_order(uint32_t bits) {
  int32_t magnitude = (int32_t)(bits & 0x7FFFFFFFUL);
  return (bits >> 31) ? -magnitude : magnitude;
}
