"""The emulated robot: differential-drive dynamics, motors, battery, encoders, IR and collisions.

`RobotPhysics.step(actuators, dt_s)` holds the motor commands for dt_s seconds, integrating in
substeps of at most `RobotConfig.substep_s`; `sensor_frame()` reads the sensors the way the
firmware sees them. Per substep:

1. TB6612FNG + battery: the PWM duty switches each motor between the battery (on-phase) and a
   short (off-phase); the battery's terminal voltage is solved together with the currents.
2. DC motor: current from the applied voltage and the back-EMF (the electrical time constant,
   ~0.1 ms, is far below the substep, so the current is quasi-static); torque through the gearbox
   (efficiency when motoring, its inverse when back-driven) minus Coulomb friction.
3. Tyres: the traction forces that keep each tyre's slip at its creep value are solved
   implicitly for both wheels at once; where one exceeds mu * N it is clipped and the tyre slides.
4. Body: forward and yaw accelerations from the two traction forces; pose by midpoint rule.
5. Walls: a footprint that would overlap a wall or post is stopped at contact (bisection) and a
   `Collision` is recorded once per contact.
Model and defaults: docs/PHYSICS.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

from emulator.physics.battery import Battery
from emulator.physics.config import STANDARD_GRAVITY_M_S2, IrMount, RobotConfig
from emulator.physics.frames import PWM_MAX, ActuatorFrame, MotorMode, SensorFrame
from emulator.physics.ir_model import IrReadingModel, NormalStream
from emulator.physics.walls import (CELL_MM, WallGeometry, point_box_distance_mm,
                                    rectangle_overlaps_box)

__all__ = ["Collision", "IrMount", "Pose", "RobotConfig", "RobotPhysics", "WheelState"]

_STATIC_FRICTION_BAND_RAD_S = 0.3  # below this wheel speed, friction holds the wheel (static)
_CONTACT_RELEASE_MM = 2.0  # a new collision is recorded once the robot moved this far from the last
_BISECTION_STEPS = 10
_NEAR_SLACK_MM = 10.0  # near walls, the boxes within reach are re-listed after this much travel


class Pose(NamedTuple):
    """World frame of docs/CONVENTIONS.md: mm from the outer south-west corner, theta 0 = East."""

    x_mm: float
    y_mm: float
    theta_rad: float


@dataclass(frozen=True, slots=True)
class Collision:
    """The footprint touched a wall or post: when, where the robot was, and what it hit."""

    time_s: float
    pose: Pose  # the pose at contact (the robot is held there)
    speed_mm_s: float  # forward speed just before contact
    obstacle: str  # e.g. "wall x=3 y=4 E" or "post x=4 y=5"
    obstacle_box_mm: tuple[float, float, float, float]  # (x_min, y_min, x_max, y_max)


@dataclass(slots=True)
class WheelState:
    """One wheel's running totals (read-only for users)."""

    speed_rad_s: float = 0.0
    angle_rad: float = 0.0
    motor_current_a: float = 0.0  # average armature current over the PWM period
    battery_current_a: float = 0.0  # this channel's draw from the battery
    traction_n: float = 0.0
    slip_mm_s: float = 0.0  # tyre surface speed minus ground speed at the contact
    slip_distance_mm: float = 0.0  # integral of |slip speed|
    battery_energy_j: float = 0.0  # energy this channel drew from the battery
    copper_loss_j: float = 0.0
    gear_loss_j: float = 0.0
    friction_loss_j: float = 0.0
    tyre_loss_j: float = 0.0


def heading_rad(direction: int) -> float:
    """World heading of a maze direction (N=0 -> pi/2, E=1 -> 0, ...)."""
    return math.pi / 2 - direction * math.pi / 2


class RobotPhysics:
    """The robot in a maze (emulator.maze.Maze). Deterministic for a given seed.

    After changing the maze's walls call `rebuild_walls()`.
    """

    def __init__(self, maze, config: RobotConfig = RobotConfig(), seed: int = 0) -> None:
        self.maze = maze
        self.config = config
        self.seed = seed
        self._rng = NormalStream(seed)
        # the calibration bench draws its own noise, so its readings depend only on the seed and
        # not on how many control ticks ran before (in real time that is the wall clock's say)
        self._bench_rng = NormalStream(seed ^ 0x5EED_BE4C)
        cfg = config
        self.walls = WallGeometry(maze, reach_mm=cfg.bounding_radius_mm + 20.0)
        self.collisions: list[Collision] = []
        self.battery = Battery(cfg.battery_cells, cfg.battery_capacity_mah,
                               cfg.battery_internal_resistance_ohm, cfg.battery_initial_charge_fraction)
        self.left = WheelState()
        self.right = WheelState()
        self.time_s = 0.0
        self.battery_voltage_v = self.battery.open_circuit_v - cfg.battery_internal_resistance_ohm * cfg.logic_current_a
        self.battery_current_a = cfg.logic_current_a
        self.battery_energy_j = 0.0  # everything drawn: both motor channels and the logic
        self.collision_loss_j = 0.0  # kinetic energy of the body lost at wall contacts
        self.forward_speed_mm_s = 0.0
        self.yaw_rate_rad_s = 0.0
        self._ambient_counts = cfg.ir_ambient_counts
        self._build_ir_models()
        self._precompute()
        self._contact_pose: Pose | None = None
        self.reset_pose()

    # --- set-up ---------------------------------------------------------------------------------
    def _precompute(self) -> None:
        cfg = self.config
        r = cfg.wheel_radius_m
        self._r = r
        self._half_base_m = cfg.wheel_base_mm / 2000.0
        self._jw = cfg.wheel_inertia_kg_m2
        self._mass = cfg.mass_kg
        self._inertia = cfg.yaw_inertia_kg_m2
        self._res = cfg.motor_resistance_ohm + cfg.driver_on_resistance_ohm
        ke = cfg.motor_back_emf_v_s_rad
        self._ke_wheel = ke * cfg.gear_ratio  # volts per wheel rad/s
        self._torque_per_amp_wheel = ke * cfg.gear_ratio  # N m at the wheel per amp, before losses
        self._eff = cfg.gear_efficiency
        self._friction_nm = cfg.gear_efficiency * self._torque_per_amp_wheel * cfg.motor_no_load_current_a
        wheel_load_n = cfg.mass_kg * STANDARD_GRAVITY_M_S2 * cfg.drive_wheel_load_fraction / 2
        self._traction_max_n = cfg.tyre_friction_coefficient * wheel_load_n
        self._creep = cfg.tyre_creep_mm_s_per_n / 1000.0
        self._a_coef = r * r / self._jw
        self._p_coef = 1.0 / self._mass
        self._q_coef = self._half_base_m ** 2 / self._inertia
        self._static_inertia = self._jw + self._mass * r * r / 2
        self._counts_per_rad = cfg.encoder_counts_per_wheel_rev / (2 * math.pi)
        self._half_length = cfg.body_length_mm / 2
        self._half_width = cfg.body_width_mm / 2
        self._body_offset = cfg.body_centre_ahead_of_axle_mm
        self._bounding = cfg.bounding_radius_mm

    def _build_ir_models(self) -> None:
        cfg = self.config
        self._ir_models = [
            IrReadingModel(gain=gain, distance_jitter_mm=cfg.ir_distance_jitter_mm,
                           adc_noise_counts=cfg.ir_adc_noise_counts, ambient_counts=self._ambient_counts,
                           difference_enabled=cfg.ir_difference_enabled, max_range_mm=cfg.ir_max_range_mm)
            for gain in cfg.ir_gain_factors
        ]

    def rebuild_walls(self) -> None:
        """Re-read the maze's walls (after editing them)."""
        self.walls.rebuild()
        self._safe_cell = None
        self._near_boxes = None

    @property
    def ambient_counts(self) -> float:
        """Ambient light on the photodiodes, in ADC counts (adds to emitter-on and -off readings)."""
        return self._ambient_counts

    @ambient_counts.setter
    def ambient_counts(self, value: float) -> None:
        if value < 0:
            raise ValueError(f"ambient_counts = {value}: must be >= 0")
        self._ambient_counts = float(value)
        self._ir_models = [replace(m, ambient_counts=self._ambient_counts) for m in self._ir_models]

    # --- state ----------------------------------------------------------------------------------
    @property
    def pose(self) -> Pose:
        return Pose(self._x, self._y, self._theta)

    @property
    def last_collision(self) -> Collision | None:
        return self.collisions[-1] if self.collisions else None

    @property
    def in_contact(self) -> bool:
        """True while the robot is held against a wall or post."""
        return self._contact_pose is not None

    @property
    def kinetic_energy_j(self) -> float:
        v = self.forward_speed_mm_s / 1000.0
        return 0.5 * (self._mass * v * v + self._inertia * self.yaw_rate_rad_s ** 2
                      + self._jw * (self.left.speed_rad_s ** 2 + self.right.speed_rad_s ** 2))

    @property
    def motor_energy_j(self) -> float:
        """Energy both motor channels drew from the battery."""
        return self.left.battery_energy_j + self.right.battery_energy_j

    @property
    def slip_distance_mm(self) -> float:
        return self.left.slip_distance_mm + self.right.slip_distance_mm

    def encoder_counts(self) -> tuple[int, int]:
        """Cumulative counts, forward positive, quantised from the wheels' rotation."""
        k = self._counts_per_rad
        return math.floor(self.left.angle_rad * k), math.floor(self.right.angle_rad * k)

    def reset_pose(self, x_mm: float | None = None, y_mm: float | None = None,
                   theta_rad: float | None = None) -> None:
        """Put the robot at rest at a pose (default: centre of the start cell, facing the start
        heading). Encoders, energy and time carry on. Raises ValueError if the footprint there
        overlaps a wall or post."""
        sx, sy = self.maze.start
        x = (sx + 0.5) * CELL_MM if x_mm is None else float(x_mm)
        y = (sy + 0.5) * CELL_MM if y_mm is None else float(y_mm)
        theta = heading_rad(int(self.maze.start_heading)) if theta_rad is None else float(theta_rad)
        hit = self._overlapping_box(x, y, theta)
        if hit is not None:
            raise ValueError(f"reset_pose({x:.1f}, {y:.1f}, {theta:.3f}): the footprint overlaps {hit[4]}")
        self._x, self._y, self._theta = x, y, theta
        self.forward_speed_mm_s = 0.0
        self.yaw_rate_rad_s = 0.0
        for wheel in (self.left, self.right):
            wheel.speed_rad_s = 0.0
            wheel.slip_mm_s = 0.0
            wheel.traction_n = 0.0
        self._safe_cell = None
        self._near_boxes = None
        self._contact_pose = None

    # --- collision ------------------------------------------------------------------------------
    def _overlapping_box(self, x: float, y: float, theta: float):
        c, s = math.cos(theta), math.sin(theta)
        cx, cy = x + self._body_offset * c, y + self._body_offset * s
        hl, hw, reach = self._half_length, self._half_width, self._bounding
        for box in self.walls.boxes_near(x, y):
            if point_box_distance_mm(x, y, box) < reach and rectangle_overlaps_box(cx, cy, c, s, hl, hw, box):
                return box
        return None

    def _is_free(self, x: float, y: float, theta: float) -> bool:
        """Cheap when far from walls: a clearance circle is reused until the robot leaves it;
        near walls only the boxes within reach of the footprint are tested, until it moves on."""
        cell = (int(x // CELL_MM), int(y // CELL_MM))
        if cell == self._safe_cell and math.hypot(x - self._safe_x, y - self._safe_y) < self._safe_margin:
            return True
        if self._near_boxes is None or math.hypot(x - self._near_x, y - self._near_y) >= _NEAR_SLACK_MM:
            boxes = self.walls.boxes_near(x, y)
            distances = [point_box_distance_mm(x, y, box) for box in boxes]
            margin = min(min(distances, default=math.inf), self.walls.reach_mm) - self._bounding
            if margin > 0:
                self._safe_cell, self._safe_x, self._safe_y, self._safe_margin = cell, x, y, margin
                self._near_boxes = None
                return True
            self._safe_cell = None
            limit = self._bounding + _NEAR_SLACK_MM
            self._near_boxes = [box for box, d in zip(boxes, distances) if d < limit]
            self._near_x, self._near_y = x, y
        c, s = math.cos(theta), math.sin(theta)
        cx, cy = x + self._body_offset * c, y + self._body_offset * s
        hl, hw = self._half_length, self._half_width
        for box in self._near_boxes:
            if rectangle_overlaps_box(cx, cy, c, s, hl, hw, box):
                return False
        return True

    def _stop_at_contact(self, x0, y0, t0, x1, y1, t1) -> None:
        """(x0, y0, t0) is free, (x1, y1, t1) overlaps: hold the robot at the last free pose."""
        previous = self._contact_pose
        impact_speed_mm_s = self.forward_speed_mm_s
        v = impact_speed_mm_s / 1000.0
        self.collision_loss_j += 0.5 * (self._mass * v * v + self._inertia * self.yaw_rate_rad_s ** 2)
        self.forward_speed_mm_s = 0.0
        self.yaw_rate_rad_s = 0.0
        if previous is not None and math.hypot(x0 - previous.x_mm, y0 - previous.y_mm) < 0.5:
            return  # still pressed against the same obstacle: stay put
        lo, hi = 0.0, 1.0
        for _ in range(_BISECTION_STEPS):
            mid = (lo + hi) / 2
            if self._overlapping_box(x0 + mid * (x1 - x0), y0 + mid * (y1 - y0), t0 + mid * (t1 - t0)) is None:
                lo = mid
            else:
                hi = mid
        box = self._overlapping_box(x0 + hi * (x1 - x0), y0 + hi * (y1 - y0), t0 + hi * (t1 - t0))
        self._x, self._y, self._theta = x0 + lo * (x1 - x0), y0 + lo * (y1 - y0), t0 + lo * (t1 - t0)
        pose = Pose(self._x, self._y, self._theta)
        if previous is None or math.hypot(pose.x_mm - previous.x_mm, pose.y_mm - previous.y_mm) > _CONTACT_RELEASE_MM:
            label = box[4] if box is not None else "wall"
            box_mm = tuple(box[:4]) if box is not None else (0.0, 0.0, 0.0, 0.0)
            self.collisions.append(Collision(self.time_s, pose, impact_speed_mm_s, label, box_mm))
        self._contact_pose = pose

    # --- dynamics -------------------------------------------------------------------------------
    def step(self, actuators: ActuatorFrame, dt_s: float) -> None:
        """Hold `actuators` for `dt_s` seconds (any dt >= 0: substepped internally)."""
        if not dt_s >= 0 or not math.isfinite(dt_s):
            raise ValueError(f"step(dt_s={dt_s}): dt_s must be a finite number >= 0")
        if dt_s == 0:
            return
        substeps = max(1, math.ceil(dt_s / self.config.substep_s - 1e-9))
        h = dt_s / substeps
        l_conn, l_duty, l_sign = _channel(actuators.mode_left, actuators.pwm_left)
        r_conn, r_duty, r_sign = _channel(actuators.mode_right, actuators.pwm_right)
        # The hot loop keeps the state in locals and writes it back at the end.
        res, kw, tpa, eff, tf = self._res, self._ke_wheel, self._torque_per_amp_wheel, self._eff, self._friction_nm
        r, jw, half_base, mass, inertia = self._r, self._jw, self._half_base_m, self._mass, self._inertia
        static_inertia, f_max = self._static_inertia, self._traction_max_n
        alpha = h * (self._a_coef + self._p_coef + self._q_coef) + self._creep
        beta = h * (self._p_coef - self._q_coef)
        det = alpha * alpha - beta * beta
        rint = self.config.battery_internal_resistance_ohm
        logic = self.config.logic_current_a
        battery = self.battery
        lw, rw = self.left, self.right
        wl, wr = lw.speed_rad_s, rw.speed_rad_s
        v, yaw = self.forward_speed_mm_s / 1000.0, self.yaw_rate_rad_s
        x, y, theta = self._x, self._y, self._theta
        duty_sum = (l_duty + r_duty) / res
        angle_l, angle_r = lw.angle_rad, rw.angle_rad
        # energies (J) L/R: battery, copper, gear, friction; slip (m) L/R; tyre (J) L/R; battery J
        acc = [0.0] * 13
        if wl == 0.0 and wr == 0.0 and v == 0.0 and yaw == 0.0 and l_duty == 0.0 and r_duty == 0.0:
            self._rest(dt_s)  # nothing moves and nothing drives it: only the logic draws current
            return
        for _ in range(substeps):
            # 1. battery and driver: battery current = logic + sum(duty * (Vb - sign * emf) / R)
            l_emf, r_emf = kw * wl, kw * wr
            vb = ((battery.open_circuit_v - rint * logic + rint * (l_duty * l_sign * l_emf + r_duty * r_sign * r_emf) / res)
                  / (1.0 + rint * duty_sum))
            # 2. motors
            tau_l, l_cur, l_batt, l_copper, l_gear = _motor_torque(
                l_conn, l_duty, l_sign, l_emf, wl, vb, h, res, tpa, eff, tf, static_inertia)
            tau_r, r_cur, r_batt, r_copper, r_gear = _motor_torque(
                r_conn, r_duty, r_sign, r_emf, wr, vb, h, res, tpa, eff, tf, static_inertia)
            acc[0] += vb * l_batt * h
            acc[1] += vb * r_batt * h
            acc[2] += l_copper * h
            acc[3] += r_copper * h
            acc[4] += l_gear * h
            acc[5] += r_gear * h
            # 3. tyres: the traction that brings each slip to its creep value, then friction limits
            g_l = wl * r - (v - yaw * half_base) + h * r * tau_l / jw
            g_r = wr * r - (v + yaw * half_base) + h * r * tau_r / jw
            f_l = (alpha * g_l - beta * g_r) / det
            f_r = (alpha * g_r - beta * g_l) / det
            if f_l > f_max or f_l < -f_max or f_r > f_max or f_r < -f_max:
                if abs(f_l) >= abs(f_r):
                    f_l = f_max if f_l > 0 else -f_max
                    f_r = min(max((g_r - beta * f_l) / alpha, -f_max), f_max)
                else:
                    f_r = f_max if f_r > 0 else -f_max
                    f_l = min(max((g_l - beta * f_r) / alpha, -f_max), f_max)
            # 4. wheels and body
            wl_new = wl + h * (tau_l - f_l * r) / jw
            wr_new = wr + h * (tau_r - f_r * r) / jw
            v_new = v + h * (f_l + f_r) / mass
            yaw_new = yaw + h * (f_r - f_l) * half_base / inertia
            if -1e-12 < v_new < 1e-12:  # keep decaying speeds out of subnormal floats
                v_new = 0.0
            if -1e-12 < yaw_new < 1e-12:
                yaw_new = 0.0
            if -1e-12 < wl_new < 1e-12:
                wl_new = 0.0
            if -1e-12 < wr_new < 1e-12:
                wr_new = 0.0
            mean_wl, mean_wr = 0.5 * (wl + wl_new), 0.5 * (wr + wr_new)
            if wl > _STATIC_FRICTION_BAND_RAD_S or wl < -_STATIC_FRICTION_BAND_RAD_S:
                acc[6] += tf * abs(mean_wl) * h
            if wr > _STATIC_FRICTION_BAND_RAD_S or wr < -_STATIC_FRICTION_BAND_RAD_S:
                acc[7] += tf * abs(mean_wr) * h
            angle_l += mean_wl * h
            angle_r += mean_wr * h
            slip_l = wl_new * r - (v_new - yaw_new * half_base)
            slip_r = wr_new * r - (v_new + yaw_new * half_base)
            acc[8] += abs(slip_l) * h
            acc[9] += abs(slip_r) * h
            acc[10] += f_l * slip_l * h
            acc[11] += f_r * slip_r * h
            mean_v_mm = 500.0 * (v + v_new)
            mean_yaw = 0.5 * (yaw + yaw_new)
            theta_mid = theta + 0.5 * mean_yaw * h
            x1 = x + mean_v_mm * math.cos(theta_mid) * h
            y1 = y + mean_v_mm * math.sin(theta_mid) * h
            t1 = theta + mean_yaw * h
            wl, wr, v, yaw = wl_new, wr_new, v_new, yaw_new
            # 5. walls
            total = logic + l_batt + r_batt
            acc[12] += vb * total * h
            battery.charge_drawn_c += total * h
            if battery.charge_drawn_c >= battery.next_refresh_c:
                battery.refresh()
            self.time_s += h
            if self._is_free(x1, y1, t1):
                x, y, theta = x1, y1, t1
                contact = self._contact_pose
                if contact is not None and math.hypot(x1 - contact.x_mm, y1 - contact.y_mm) > _CONTACT_RELEASE_MM:
                    self._contact_pose = None
            else:
                self._x, self._y, self._theta = x, y, theta
                self.forward_speed_mm_s, self.yaw_rate_rad_s = v * 1000.0, yaw
                self._stop_at_contact(x, y, theta, x1, y1, t1)
                x, y, theta = self._x, self._y, self._theta
                v, yaw = 0.0, 0.0
        for wheel, k in ((lw, 0), (rw, 1)):
            wheel.battery_energy_j += acc[0 + k]
            wheel.copper_loss_j += acc[2 + k]
            wheel.gear_loss_j += acc[4 + k]
            wheel.friction_loss_j += acc[6 + k]
            wheel.slip_distance_mm += acc[8 + k] * 1000.0
            wheel.tyre_loss_j += acc[10 + k]
        lw.motor_current_a, rw.motor_current_a = l_cur, r_cur
        lw.battery_current_a, rw.battery_current_a = l_batt, r_batt
        self.battery_energy_j += acc[12]
        lw.angle_rad, rw.angle_rad = angle_l, angle_r
        lw.speed_rad_s, rw.speed_rad_s = wl, wr
        lw.slip_mm_s = (wl * r - (v - yaw * half_base)) * 1000.0
        rw.slip_mm_s = (wr * r - (v + yaw * half_base)) * 1000.0
        lw.traction_n, rw.traction_n = f_l, f_r
        self.forward_speed_mm_s, self.yaw_rate_rad_s = v * 1000.0, yaw
        self._x, self._y, self._theta = x, y, theta
        self.battery_voltage_v = vb
        self.battery_current_a = total

    def _rest(self, dt_s: float) -> None:
        logic = self.config.logic_current_a
        vb = self.battery.open_circuit_v - self.config.battery_internal_resistance_ohm * logic
        for wheel in (self.left, self.right):
            wheel.motor_current_a = wheel.battery_current_a = 0.0
        self.battery_energy_j += vb * logic * dt_s
        self.battery.draw(logic, dt_s)
        self.battery_voltage_v, self.battery_current_a = vb, logic
        self.time_s += dt_s

    # --- sensors --------------------------------------------------------------------------------
    def ir_distances_mm(self) -> tuple[float, ...]:
        """True distance along each IR beam to the nearest wall face (max range if none)."""
        c, s = math.cos(self._theta), math.sin(self._theta)
        max_mm = self.config.ir_max_range_mm
        out = []
        for mount in self.config.ir_mounts:
            sx = self._x + mount.forward_mm * c - mount.left_mm * s
            sy = self._y + mount.forward_mm * s + mount.left_mm * c
            out.append(self.walls.ray_distance_mm(sx, sy, self._theta + mount.angle_rad, max_mm))
        return tuple(out)

    def ir_reading_at_mm(self, sensor: int, distance_mm: float) -> int:
        """One reading of `sensor` with a target `distance_mm` in front of it (a calibration
        bench: a card held at a ruler distance), with the sensor's own gain and noise."""
        return self._ir_models[sensor].read(distance_mm, self._bench_rng)

    def sensor_frame(self) -> SensorFrame:
        """The sensors now, as the firmware reads them (IR with noise, encoders, battery)."""
        rng = self._rng
        m0, m1, m2, m3 = self._ir_models
        d0, d1, d2, d3 = self.ir_distances_mm()
        ir = (m0.read(d0, rng), m1.read(d1, rng), m2.read(d2, rng), m3.read(d3, rng))
        left, right = self.encoder_counts()
        return SensorFrame(
            time_ms=int(self.time_s * 1000.0 + 1e-6),
            ir_raw=ir,
            encoder_left=left,
            encoder_right=right,
            battery_mv=int(round(self.battery_voltage_v * 1000.0)),
        )


def _motor_torque(connected: bool, duty: float, sign: float, emf: float, omega: float, vb: float, h: float,
                  res: float, torque_per_amp: float, eff: float, friction_nm: float,
                  static_inertia: float) -> tuple[float, float, float, float, float]:
    """One channel for one substep: (net torque at the wheel N m, average motor current A,
    battery current A, copper loss W, gear loss W)."""
    if connected:
        i_on = (sign * vb - emf) / res  # PWM on-phase: the battery across the motor
        i_off = -emf / res  # PWM off-phase: terminals shorted
        current = duty * i_on + (1.0 - duty) * i_off
        battery_current = duty * sign * i_on
        copper_w = res * (duty * i_on * i_on + (1.0 - duty) * i_off * i_off)
    else:
        current = battery_current = copper_w = 0.0
    shaft_nm = torque_per_amp * current  # at the wheel, before gear losses
    shaft_power = shaft_nm * omega
    torque = shaft_nm * eff if shaft_power >= 0 else shaft_nm / eff
    gear_w = abs(shaft_power - torque * omega)
    if omega > _STATIC_FRICTION_BAND_RAD_S:
        torque -= friction_nm
    elif omega < -_STATIC_FRICTION_BAND_RAD_S:
        torque += friction_nm
    else:  # static: friction holds the wheel up to its limit
        hold = torque + static_inertia * omega / h
        torque -= min(max(hold, -friction_nm), friction_nm)
    return torque, current, battery_current, copper_w, gear_w


def _channel(mode: int, pwm: int) -> tuple[bool, float, float]:
    """(terminals connected, duty 0..1, direction sign) of one TB6612FNG channel.

    DRIVE with PWM 0 is a short brake, as on the real chip (PWM low = short brake)."""
    if mode == MotorMode.STOP:
        return False, 0.0, 1.0
    if mode == MotorMode.SHORT_BRAKE:
        return True, 0.0, 1.0
    duty = min(abs(pwm), PWM_MAX) / PWM_MAX
    return True, duty, (1.0 if pwm >= 0 else -1.0)
