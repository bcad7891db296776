/* fixed_point.cpp: see fixed_point.h. */
#include "fixed_point.h"

#define F32_MANTISSA_BITS 23
#define F32_EXPONENT_BIAS 127

/* magnitude / 2^shift rounded to the nearest integer, halves to the even one (1 <= shift <= 31):
 * one out-of-line copy for both conversions. kept is the quotient with the half's bit below it;
 * sticky says whether any bit below the half's is set. */
static __attribute__((noinline)) uint32_t shift_right_half_even(uint32_t magnitude, uint8_t shift) {
  uint32_t kept = magnitude >> (shift - 1);
  bool sticky = (kept << (shift - 1)) != magnitude;
  if ((kept & 1) && (sticky || (kept & 2))) kept += 2; /* above the half, or a half with an odd quotient */
  return kept >> 1;
}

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
    magnitude = shift_right_half_even(mantissa, (uint8_t)-shift);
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
  /* magnitude now has its top bit at 31: keep 24 bits, the 8 below rounded, halves to even */
  uint32_t mantissa = shift_right_half_even(magnitude, 8);
  if (mantissa == 0x1000000UL) { /* rounded up to the next power of two */
    mantissa >>= 1;
    top++;
  }
  uint32_t exponent = (uint32_t)(top - frac_bits + F32_EXPONENT_BIAS);
  return sign | (exponent << F32_MANTISSA_BITS) | (mantissa & 0x7FFFFFUL);
}

/* out of line: param_set calls it three times (-14 B measured) */
__attribute__((noinline)) int32_t f32_bits_order(uint32_t bits) {
  int32_t magnitude = (int32_t)(bits & 0x7FFFFFFFUL);
  return (bits >> 31) ? -magnitude : magnitude;
}
