"""Physical parameters of the emulated robot (`RobotConfig`), with units in every name.

The defaults describe a robot like the paper's: an Arduino Nano board about 100 x 90 mm and
180 g, two 6 V N20 gear motors (30:1, ~500 rpm no-load at the wheel) with 7-pole magnetic
encoders, a TB6612FNG driver, a 2S LiPo, and four reflective IR sensors. docs/PHYSICS.md gives
the reason for each number.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

STANDARD_GRAVITY_M_S2 = 9.80665


@dataclass(frozen=True, slots=True)
class IrMount:
    """Where one IR sensor sits on the robot: robot frame, origin at the wheel axle's centre,
    x forward, y to the left, beam angle counter-clockwise from straight ahead."""

    forward_mm: float
    left_mm: float
    angle_rad: float


def _default_ir_mounts() -> tuple[IrMount, IrMount, IrMount, IrMount]:
    half_pi = math.pi / 2
    return (
        IrMount(forward_mm=35.0, left_mm=40.0, angle_rad=half_pi),  # LEFT, looks left
        IrMount(forward_mm=48.0, left_mm=22.0, angle_rad=0.0),  # FRONT_LEFT, looks ahead
        IrMount(forward_mm=48.0, left_mm=-22.0, angle_rad=0.0),  # FRONT_RIGHT, looks ahead
        IrMount(forward_mm=35.0, left_mm=-40.0, angle_rad=-half_pi),  # RIGHT, looks right
    )


@dataclass(frozen=True)
class RobotConfig:
    """Everything physical about the robot. All lengths in mm unless the name says otherwise."""

    # --- body -------------------------------------------------------------------------------
    body_length_mm: float = 100.0  # footprint along the heading (rule: at most 168)
    body_width_mm: float = 90.0  # footprint across, wheels included (rule: at most 168)
    body_centre_ahead_of_axle_mm: float = 0.0  # footprint centre relative to the axle centre
    mass_kg: float = 0.180
    yaw_inertia_kg_m2: float = 2.0e-4  # about the axle centre (a 100x90 mm plate would be 2.7e-4)
    drive_wheel_load_fraction: float = 0.85  # of the weight on the two tyres (rest on the skid)

    # --- wheels and tyres ---------------------------------------------------------------------
    wheel_diameter_mm: float = 32.0
    wheel_base_mm: float = 78.0  # between the tyres' contact lines
    tyre_friction_coefficient: float = 0.8  # rubber/silicone on painted MDF
    tyre_creep_mm_s_per_n: float = 4.0  # micro-slip speed per newton of traction (0 = none)

    # --- N20 gear motor (datasheet terms, at the rated voltage) --------------------------------
    motor_rated_voltage_v: float = 6.0
    motor_no_load_speed_rpm: float = 15000.0  # at the motor shaft, rated voltage
    motor_no_load_current_a: float = 0.06
    motor_stall_current_a: float = 0.75  # at the rated voltage
    motor_rotor_inertia_kg_m2: float = 2.5e-8  # at the motor shaft
    gear_ratio: float = 30.0  # motor turns per wheel turn
    gear_efficiency: float = 0.75

    # --- TB6612FNG ----------------------------------------------------------------------------
    driver_on_resistance_ohm: float = 0.5  # high-side + low-side switch, one channel

    # --- encoders -----------------------------------------------------------------------------
    encoder_pulses_per_motor_rev: int = 7  # 7-pole-pair magnetic disc, one channel
    encoder_edges_counted: int = 2  # both edges of channel A (one INT pin per wheel on a Nano)

    # --- battery (2S LiPo) --------------------------------------------------------------------
    battery_cells: int = 2
    battery_capacity_mah: float = 300.0
    battery_internal_resistance_ohm: float = 0.15  # pack + wiring
    battery_initial_charge_fraction: float = 0.9
    logic_current_a: float = 0.05  # Nano, regulator, IR emitters (average)

    # --- IR sensors ---------------------------------------------------------------------------
    ir_mounts: tuple[IrMount, IrMount, IrMount, IrMount] = field(default_factory=_default_ir_mounts)
    ir_max_range_mm: float = 300.0  # beyond this no reflection is seen
    ir_gain_factors: tuple[float, float, float, float] = (1.0, 1.04, 0.96, 1.03)  # per-sensor bias
    ir_distance_jitter_mm: float = 2.0  # random target-distance jitter per reading (1 sigma)
    ir_adc_noise_counts: float = 1.0  # electrical noise per ADC conversion (1 sigma)
    ir_ambient_counts: float = 0.0  # ambient light seen by the photodiode, in ADC counts
    ir_difference_enabled: bool = True  # report emitter-on minus emitter-off (else emitter-on)

    # --- simulation ---------------------------------------------------------------------------
    substep_s: float = 0.001  # the largest internal integration step
    implicit_motor_damping: bool = False  # back-EMF damping at the substep's end (large substeps)

    def __post_init__(self) -> None:
        positive = (
            "body_length_mm", "body_width_mm", "mass_kg", "yaw_inertia_kg_m2",
            "wheel_diameter_mm", "wheel_base_mm", "motor_rated_voltage_v",
            "motor_no_load_speed_rpm", "motor_stall_current_a", "motor_rotor_inertia_kg_m2",
            "gear_ratio", "gear_efficiency", "battery_capacity_mah", "ir_max_range_mm", "substep_s",
        )
        for name in positive:
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"RobotConfig.{name} = {value!r} must be > 0")
        for name in ("body_length_mm", "body_width_mm"):
            if getattr(self, name) > 168.0:
                raise ValueError(f"RobotConfig.{name} = {getattr(self, name)} exceeds the 168 mm rule")
        if not 0 <= self.motor_no_load_current_a < self.motor_stall_current_a:
            raise ValueError("RobotConfig.motor_no_load_current_a must be in 0..motor_stall_current_a")
        if not 0 < self.drive_wheel_load_fraction <= 1:
            raise ValueError(f"RobotConfig.drive_wheel_load_fraction = {self.drive_wheel_load_fraction} "
                             "must be in (0, 1]")
        if not 0 < self.battery_initial_charge_fraction <= 1:
            raise ValueError("RobotConfig.battery_initial_charge_fraction must be in (0, 1]")
        if len(self.ir_mounts) != 4 or len(self.ir_gain_factors) != 4:
            raise ValueError("RobotConfig.ir_mounts and ir_gain_factors need exactly 4 entries")
        if self.substep_s > 0.005:
            raise ValueError(f"RobotConfig.substep_s = {self.substep_s} s: at most 0.005 s is stable")

    # --- derived quantities (SI unless the name says otherwise) ---------------------------------
    @property
    def wheel_radius_m(self) -> float:
        return self.wheel_diameter_mm / 2000.0

    @property
    def motor_resistance_ohm(self) -> float:
        """Armature resistance: rated voltage over stall current."""
        return self.motor_rated_voltage_v / self.motor_stall_current_a

    @property
    def motor_back_emf_v_s_rad(self) -> float:
        """Back-EMF constant (= torque constant in N m/A) from the no-load point."""
        no_load_rad_s = self.motor_no_load_speed_rpm * 2 * math.pi / 60
        back_emf_v = self.motor_rated_voltage_v - self.motor_no_load_current_a * self.motor_resistance_ohm
        return back_emf_v / no_load_rad_s

    @property
    def wheel_inertia_kg_m2(self) -> float:
        """Rotor inertia reflected to the wheel (the wheel's own is negligible beside it)."""
        return self.motor_rotor_inertia_kg_m2 * self.gear_ratio ** 2

    @property
    def encoder_counts_per_wheel_rev(self) -> int:
        return self.encoder_pulses_per_motor_rev * self.encoder_edges_counted * int(self.gear_ratio)

    @property
    def mm_per_encoder_count(self) -> float:
        return math.pi * self.wheel_diameter_mm / self.encoder_counts_per_wheel_rev

    @property
    def wheel_no_load_speed_rpm(self) -> float:
        return self.motor_no_load_speed_rpm / self.gear_ratio

    @property
    def bounding_radius_mm(self) -> float:
        """Radius around the axle centre that contains the whole footprint."""
        half_length = self.body_length_mm / 2 + abs(self.body_centre_ahead_of_axle_mm)
        return math.hypot(half_length, self.body_width_mm / 2)


# The emulator's robot (emulator/device/simulated_robot.py: `gs emulate`, `gs experiment`, the
# campaigns): 4 ms substeps with the back-EMF damping taken implicitly, about twice as fast as
# the 1 ms default for the same contest (the same moves; contest times within the seeds' own
# spread: `python -m emulator.physics.step_error`, docs/PHYSICS.md).
EMULATOR_CONFIG = RobotConfig(substep_s=0.004, implicit_motor_damping=True)
