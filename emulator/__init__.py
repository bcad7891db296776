"""The micromouse emulator: maze model, planners, robot physics, controller, device-side protocol."""
