"""The emulator's device side: the board answering the protocol, its ports, faults and clock.

- `simulated_robot.SimulatedRobot`: controller + physics stepped one control tick at a time.
- `board.Board`: the protocol as the firmware answers it (no threads, no I/O).
- `runner.BoardRunner`: the loop that serves a Board over a port on a simulation clock.
- `pty_port.PtyPort`, `inprocess_port.InProcessPort`: the ports; `protocol_emu`: pyserial's
  `emu://` URL handler. `faults`: the fault spec. `server.Emulator`: all of it wired together.

docs/EMULATOR.md describes the behaviour, the URL and the fault grammar.
"""
