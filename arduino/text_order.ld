/* micromouse text_order.ld: function placement for -mrelax (the Makefile inserts this after the
   default linker script's *(.text) line; see LDFLAGS there).
   A call or jump whose target lies within +-4 KB becomes rcall/rjmp, 2 B instead of 4, so the
   sections below come first, in this order: the control tick and the motion code that calls the
   float library (avr-libc's fplib) most, the library itself in their middle, then its other callers,
   libgcc (the -mcall-prologues prologue/epilogue, divisions) and the link code next to avr-libc.
   Everything not named here follows in the compiler's order (*(.text.*)). The order only moves
   code: a name that no longer exists (a renamed function) costs bytes, never correctness.
   Names are the mangled function names; '*' also takes the clones LTO makes (.constprop.N ...).
   The order was found by a search over the call graph of the linked ELF (avr-objdump -d) that
   counts the calls within range. */
*(.text._ZN6Motion12output_brakeEv*)
*(.text._ZN10Controller4tickERK11SensorFrameR13ActuatorFrame*)
*(.text._ZN6Motion12init_profileEf*)
*(.text._ZN6Motion12profile_doneEll)
*(.text._Z13counts_halvedlh)
*(.text._ZN6Motion11enter_brakeEv*)
*(.text._ZL8smoothedff*)
*(.text._ZN10Controller10after_tickEv)
*(.text._ZNK10WallSensor11distance_mmEh)
*(.text._Z11param_valueh)
*(.text._ZN12PdController6updateEfff)
*(.text.avr-libc.fplib)
*(.text._ZN10Controller13start_forwardEv*)
*(.text._ZN10Controller10start_turnEv)
*(.text._ZN6Motion5beginEhll*)
*(.text.libgcc*)
*(.text._ZL12param_numberhh*)
*(.text._ZN13RobotGeometry4loadEv*)
*(.text._Z9param_sethf)
*(.text._ZN16TrapezoidProfile6updateEfff)
*(.text._ZNK10WallSensor7verdictEb)
*(.text._ZL7convertjh)
*(.text._ZN10Controller8dispatchEhhb*)
*(.text._ZL11value_checkhf*)
*(.text._ZL9table_q16PKij)
*(.text._ZL11record_walkh*)
*(.text._ZL16send_param_valueh)
*(.text._Z17link_flush_eventsv)
*(.text._Z12board_cyclesv)
*(.text.avr-libc)
*(.text._ZL19count_dropped_framev*)
*(.text._ZL17handle_hil_sensorPKh*)
*(.text._ZN9FloodFill5floodERK8KnownMapRK8GoalAreab*)
*(.text._ZL14start_transferhjjhi*)
*(.text._Z32board_serial_available_for_writev)
*(.text._Z12board_millisv)
