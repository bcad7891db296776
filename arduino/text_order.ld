/* micromouse text_order.ld: function placement for -mrelax (the Makefile inserts this after the
   default linker script's *(.text) line; see LDFLAGS there).
   A call or jump whose target lies within +-4 KB becomes rcall/rjmp, 2 B instead of 4, so the
   sections below come first, in this order: the control tick and the motion code, the float
   library (avr-libc's fplib) they call about a hundred times, its other callers (walls,
   parameters), libgcc (the -mcall-prologues prologue and epilogue, the divisions) amid the profile
   and the pose, then the link code around avr-libc. Everything not named here follows in the
   compiler's order (*(.text.*)). The order only moves code: a name that no longer exists (a
   renamed function) costs bytes, never correctness. Names are mangled; '*' also takes the clones
   LTO makes (.constprop.N, .lto_priv.N). The order came from a search over the call graph of the
   linked ELF (avr-objdump -d) counting the calls within range (1,055 of 1,203 short). */
/* the control tick and the motion */
*(.text._ZL15magnitude_floorfff*)
*(.text._ZN10Controller8dispatchEhhb*)
*(.text._ZN6Motion5beginEhll*)
*(.text._ZN10Controller4tickERK11SensorFrameR13ActuatorFrame*)
*(.text._ZN13RobotGeometry4loadEv*)
*(.text._ZNK10WallSensor11distance_mmEh)
*(.text._ZN6Motion12init_profileEf*)
*(.text._ZN10Controller13start_forwardEv*)
*(.text._ZN12PdController6updateEfff)
*(.text._ZN6Motion11enter_brakeEv*)
*(.text._Z13counts_halvedlh)
*(.text._ZL8smoothedff*)
*(.text._Z11param_valueh)
*(.text._ZN6Motion12output_brakeEv*)
*(.text._ZN10Controller10start_turnEv)
*(.text._ZN6Motion12profile_doneEll)
/* the float library */
*(.text.avr-libc.fplib)
/* its other callers: walls, parameters */
*(.text._ZNK10WallSensor7verdictEb)
*(.text._ZL7convertjh)
*(.text._Z21params_reset_defaultsv)
*(.text._Z9param_sethf)
*(.text._ZL12param_numberhh*)
/* libgcc, then the profile, the pose and the link */
*(.text.libgcc*)
*(.text._ZN16TrapezoidProfile6updateEfff)
*(.text._ZN10Controller10after_tickEv)
*(.text._ZL9table_q16PKij)
*(.text._ZL17continue_transferv*)
*(.text._ZL10after_tickv*)
*(.text._Z12board_cyclesv)
*(.text._ZL11value_checkhf*)
*(.text._ZL11record_walkh*)
*(.text._ZL16send_param_valueh)
*(.text._Z17link_flush_eventsv)
*(.text._ZL17handle_hil_sensorPKh*)
/* avr-libc (memcpy, memset, EEPROM, strncpy_P) and the link's small helpers */
*(.text.avr-libc)
*(.text._ZL14send_map_chunkhjh)
*(.text._Z12motors_brakev)
*(.text._ZL14start_transferhjjhi*)
*(.text._Z12board_millisv)
*(.text._Z15link_send_hellov)
*(.text._Z32board_serial_available_for_writev)
*(.text._Z11params_savev)
