"""Rigid wheel on Bekker-Wong soil: the contact forces of all wheels in one call.

The model is Wong and Reece's rigid wheel with the Janosi-Hanamoto shear law and
Ishigami's lateral force. Angles are measured at the wheel centre from the downward
vertical, positive towards the direction of travel; a rim point at angle theta lies at
depth d = r (cos(theta) - cos(theta_1)) below the original soil surface, where
cos(theta_1) = 1 - h / r and h is the sinkage of the wheel's lowest point.

- Normal stress: the soil's pressure-sinkage curve sigma(d), Bekker's k d^n on virgin
  soil with k = k_c / b + k_phi. In front of the stress peak theta_m it is read at the
  rim point's own depth; behind it, at the depth of the mirrored front point (Wong and
  Reece's linear angle map), so it falls to zero at the rear angle theta_2.
- Soil that a wheel has already compacted (a rut with floor z_f, the plastic depth
  left after elastic rebound) is reloaded along sigma = K_u (d - z_f) until that line
  meets the virgin curve: sigma(d) = min(k d^n, K_u (d - z_f)) for d > z_f. Contact
  then starts at the rut floor, the effective entry angle
  theta_e = acos(1 - (h - z_f) / r), which replaces theta_1 in theta_m and in the
  shear displacement. The soil's state is kept as the floor z_f, not as the depth z_p
  where the line meets the virgin curve (z_f = z_p - k z_p^n / K_u): z_f is what a
  passing wheel leaves, its sinkage minus the elastic rebound (:meth:`plastic_depth`),
  so the depth imprinted into the soil grid is the next wheel's ``rut_depth`` as it
  is. (For n > 1 the line would cross the virgin curve again at a depth far beyond
  any wheel radius, so the minimum is exact for the depths that occur.)
- Shear: tau = (c + sigma tan(phi)) (1 - exp(-|j| / K)) with the sign of j,
  j = r [(theta_e - theta) - nu (sin(theta_e) - sin(theta))] and nu = v / (r omega),
  which is 1 - s when driving and 1 / (1 + s) when skidding.
- Lateral (Ishigami 2007): j_y = r nu (theta_e - theta) tan(beta),
  tau_y = (c + sigma tan(phi)) (1 - exp(-|j_y| / k_y)) and the side bulldozing force
  R_b = D1 (c d + D2 gamma d^2 / 2) with X_c = 45 deg - phi / 2, gamma = rho g.
  Ishigami's R_b switches on at any non-zero slip angle, a step an integrator cannot
  take; here it is mobilised with the same factor 1 - exp(-|j_y| / k_y) as tau_y.
- Resultants: W = r b int(sigma cos + tau sin), DP = r b int(tau cos - sigma sin),
  T = r^2 b int(tau), F_y = int(r b tau_y + R_b (r - d cos)), over [theta_2, theta_e].

Each of the two regions [theta_2, theta_m] and [theta_m, theta_e] is integrated with
the same symmetric Gauss-Legendre rule mapped per wheel, so the kink of sigma at
theta_m never falls inside a panel and the rear stresses are the front ones reversed.
There is no Python loop over wheels or nodes: a few per-wheel values are spread over
all nodes (angles, weights and offsets) by one matrix product, the integrands are
arrays of shape (2 nodes, n_wheels) in preallocated buffers, and the integrals of all
wheels come out of one batched matrix product.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rot_ros.errors import ConfigError
from rot_ros.terramechanics.soil import Soil

MARS_GRAVITY = 3.721
"""Surface gravity of Mars [m/s^2], the default for the bulldozing weight rho g."""

DEFAULT_NODES = 8
"""Gauss-Legendre nodes per region: integrals within 0.1 % of adaptive quadrature on
virgin soil, 0.5 % in a rut (where the reload line meets the virgin curve in a panel)."""

MIN_SLIP = -0.99
"""Skid slips below this are clipped: a locked wheel (s = -1) has nu = v / (r omega) = inf."""


# Rows of per-wheel values, written on each call. One matrix product turns them into
# the per-node blocks below.
_END_ROWS = (
    "t_e", "t_m", "t_2", "one", "r_minus_h", "nu", "nu_sin_t_e", "lateral_rate",
    "reload_offset",
)  # fmt: skip
_T_E, _T_M, _T_2, _ONE, _R_MINUS_H, _NU, _NU_SIN_T_E, _LATERAL_RATE, _RELOAD_OFFSET = range(
    len(_END_ROWS)
)
# Per-node blocks of the work buffer, each of shape (2 nodes, n_wheels): front nodes
# first, then rear nodes. The first two are computed (cos and sin times the weight), the
# rest come from the matrix product.
_MAPPED_BLOCKS = (
    "weight", "weight_again", "theta", "theta_minus_quarter", "gap", "shear_base",
    "r_minus_h", "nu", "lateral_rate", "reload_offset",
)  # fmt: skip
_BLOCKS = ("cos_weight", "sin_weight", *_MAPPED_BLOCKS)
_B_WEIGHT = _BLOCKS.index("weight")
_B_THETA = _BLOCKS.index("theta")
_B_GAP = _BLOCKS.index("gap")
_B_SHEAR_BASE = _BLOCKS.index("shear_base")
_B_R_MINUS_H = _BLOCKS.index("r_minus_h")
_B_NU = _BLOCKS.index("nu")
_B_LATERAL_RATE = _BLOCKS.index("lateral_rate")
_B_RELOAD_OFFSET = _BLOCKS.index("reload_offset")

# numpy constants: arithmetic with a 0-d array is cheaper than with a Python float.
_ZERO = np.array(0.0)
_ONE_0D = np.array(1.0)
_MINUS_ONE = np.array(-1.0)
_NO_RELOAD_LINE = np.array(-1e300)


@dataclass(frozen=True, slots=True)
class _Buffers:
    """Work arrays of one contact, and the views of them each call reads or writes."""

    ends: np.ndarray  # (len(_END_ROWS), n_wheels)
    t_e: np.ndarray
    t_m: np.ndarray
    t_2: np.ndarray
    r_minus_h: np.ndarray
    nu: np.ndarray
    nu_sin_t_e: np.ndarray
    lateral_rate: np.ndarray
    reload_offset: np.ndarray
    mapped: np.ndarray  # the blocks the node map fills, as one (rows, n_wheels) array
    weighted_trig: np.ndarray  # blocks cos w, sin w
    weights_twice: np.ndarray
    angles: np.ndarray  # blocks theta, theta - pi / 2
    gap_nodes: np.ndarray
    shear_base_nodes: np.ndarray
    r_minus_h_nodes: np.ndarray
    nu_nodes: np.ndarray
    lateral_rate_nodes: np.ndarray
    reload_offset_front: np.ndarray
    trig: np.ndarray  # cos(theta), sin(theta)
    cos: np.ndarray
    sin: np.ndarray
    depth: np.ndarray
    depth_front: np.ndarray
    sigma: np.ndarray
    sigma_front: np.ndarray
    sigma_rear: np.ndarray
    sigma_front_reversed: np.ndarray
    tau: np.ndarray
    lateral: np.ndarray
    integrands_by_wheel: np.ndarray  # (n_wheels, 3, 2 nodes)
    node_rows_by_wheel: np.ndarray  # (n_wheels, 2 nodes, 3): cos w, sin w, w
    scale: np.ndarray  # (n_wheels, 4)
    lateral_sign: np.ndarray

    @classmethod
    def allocate(cls, n_wheels: int, nodes: int, scale: np.ndarray) -> _Buffers:
        # Zero-filled, so that no garbage (NaN, denormals) ever enters the arithmetic.
        ends = np.zeros((len(_END_ROWS), n_wheels))
        ends[_ONE] = 1.0
        blocks = np.zeros((len(_BLOCKS), 2 * nodes, n_wheels))
        first_mapped = _BLOCKS.index(_MAPPED_BLOCKS[0])
        trig = np.zeros((2, 2 * nodes, n_wheels))
        depth = np.zeros((2 * nodes, n_wheels))
        integrands = np.zeros((3, 2 * nodes, n_wheels))  # sigma, tau, lateral
        sigma = integrands[0]
        return cls(
            ends=ends,
            t_e=ends[_T_E],
            t_m=ends[_T_M],
            t_2=ends[_T_2],
            r_minus_h=ends[_R_MINUS_H],
            nu=ends[_NU],
            nu_sin_t_e=ends[_NU_SIN_T_E],
            lateral_rate=ends[_LATERAL_RATE],
            reload_offset=ends[_RELOAD_OFFSET],
            mapped=blocks[first_mapped:].reshape(-1, n_wheels),
            weighted_trig=blocks[:2],
            weights_twice=blocks[_B_WEIGHT : _B_WEIGHT + 2],
            angles=blocks[_B_THETA : _B_THETA + 2],
            gap_nodes=blocks[_B_GAP],
            shear_base_nodes=blocks[_B_SHEAR_BASE],
            r_minus_h_nodes=blocks[_B_R_MINUS_H],
            nu_nodes=blocks[_B_NU],
            lateral_rate_nodes=blocks[_B_LATERAL_RATE],
            reload_offset_front=blocks[_B_RELOAD_OFFSET, :nodes],
            trig=trig,
            cos=trig[0],
            sin=trig[1],
            depth=depth,
            depth_front=depth[:nodes],
            sigma=sigma,
            sigma_front=sigma[:nodes],
            sigma_rear=sigma[nodes:],
            sigma_front_reversed=sigma[nodes - 1 :: -1],
            tau=integrands[1],
            lateral=integrands[2],
            integrands_by_wheel=integrands.transpose(2, 0, 1),
            node_rows_by_wheel=blocks[:3].transpose(2, 1, 0),
            scale=scale,
            lateral_sign=scale[:, 3],
        )


@dataclass(slots=True)
class WheelForces:
    """Soil forces on each wheel; every field is an array of shape (n_wheels,).

    Attributes:
        normal_force: F_z along the terrain normal [N], >= 0.
        drawbar_pull: F_x along the wheel heading [N], thrust minus resistance,
            positive forward.
        lateral_force: F_y along the wheel axle [N]; opposes the lateral slip, so its
            sign is that of -slip_angle.
        resisting_torque: T [N m], the moment of the shear stress about the axle. The
            soil's moment on the wheel is -T about the spin direction: a driving wheel
            (T > 0) needs its motor to supply T, a skidding wheel may see T < 0.
        entry_angle: theta_e [rad], where the rim first touches the soil (theta_1 on
            virgin soil, later in a rut).
        exit_angle: theta_2 [rad], where the rim leaves the soil (<= 0).
    """

    normal_force: np.ndarray
    drawbar_pull: np.ndarray
    lateral_force: np.ndarray
    resisting_torque: np.ndarray
    entry_angle: np.ndarray
    exit_angle: np.ndarray


def _positive_array(value: ArrayLike, what: str) -> np.ndarray:
    array = np.atleast_1d(np.asarray(value, dtype=float))
    if array.ndim != 1 or array.size == 0:
        raise ConfigError(f"{what} must be a number or a 1-D list of numbers")
    if not np.all(np.isfinite(array)) or np.any(array <= 0.0):
        raise ConfigError(f"{what} must be positive and finite, got {array.tolist()}")
    return array


def _symmetric_gauss_legendre(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1], exactly symmetric about 1/2."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    x = 0.5 * (x - x[::-1])
    w = 0.5 * (w + w[::-1])
    return 0.5 * (1.0 + x), 0.5 * w


def _node_map(nodes: int) -> np.ndarray:
    """Matrix that turns the ``_END_ROWS`` of all wheels into the ``_MAPPED_BLOCKS``.

    Front nodes: theta = t_m + u (t_e - t_m); rear nodes: theta = t_2 + u (t_m - t_2),
    with Gauss-Legendre nodes u and weights w on [0, 1].

    Returns:
        Array of shape (len(_MAPPED_BLOCKS) * 2 * nodes, len(_END_ROWS)).
    """
    u, w = _symmetric_gauss_legendre(nodes)
    ones, zeros = np.ones(nodes), np.zeros(nodes)
    # Block -> {end row: (coefficients on the front nodes, on the rear nodes)}.
    weight = {"t_e": (w, zeros), "t_m": (-w, w), "t_2": (zeros, -w)}
    theta = {"t_e": (u, zeros), "t_m": (1.0 - u, u), "t_2": (zeros, 1.0 - u)}
    gap = {"t_e": (1.0 - u, ones), "t_m": (u - 1.0, -u), "t_2": (zeros, u - 1.0)}
    quarter_turn = {"one": (-0.5 * math.pi * ones, -0.5 * math.pi * ones)}
    contents = {
        "weight": weight,
        "weight_again": weight,
        "theta": theta,
        "theta_minus_quarter": theta | quarter_turn,  # its cosine is sin(theta)
        "gap": gap,  # t_e - theta
        "shear_base": gap | {"nu_sin_t_e": (-ones, -ones)},
        **{name: {name: (ones, ones)} for name in _MAPPED_BLOCKS[-4:]},
    }
    node_map = np.zeros((len(_MAPPED_BLOCKS), 2 * nodes, len(_END_ROWS)))
    for block_index, block in enumerate(_MAPPED_BLOCKS):
        for row_name, (front, rear) in contents[block].items():
            row = _END_ROWS.index(row_name)
            node_map[block_index, :nodes, row] = front
            node_map[block_index, nodes:, row] = rear
    return node_map.reshape(-1, len(_END_ROWS))


class WheelSoilContact:
    """Forces of a set of rigid wheels on one soil, vectorised over the wheels.

    Args:
        soil: The soil under every wheel.
        radius: Wheel radius r [m], one value or one per wheel.
        width: Wheel width b [m], one value or one per wheel.
        nodes: Gauss-Legendre nodes on each of the two contact regions (>= 2).
        gravity: Gravitational acceleration for the bulldozing weight [m/s^2].

    Raises:
        ConfigError: Non-positive or non-finite dimensions, mismatched lengths, or fewer
            than two nodes.
    """

    def __init__(
        self,
        soil: Soil,
        radius: ArrayLike,
        width: ArrayLike,
        nodes: int = DEFAULT_NODES,
        *,
        gravity: float = MARS_GRAVITY,
    ) -> None:
        radius_array = _positive_array(radius, "wheel radius")
        width_array = _positive_array(width, "wheel width")
        try:
            radius_array, width_array = np.broadcast_arrays(radius_array, width_array)
        except ValueError:
            raise ConfigError(
                f"{radius_array.size} wheel radii do not match {width_array.size} widths"
            ) from None
        if isinstance(nodes, bool) or not isinstance(nodes, int) or nodes < 2:
            raise ConfigError(f"nodes must be an integer >= 2, got {nodes!r}")
        if not math.isfinite(gravity) or gravity <= 0.0:
            raise ConfigError(f"gravity must be positive and finite, got {gravity!r}")
        self.soil = soil
        self.radius = radius_array.copy()
        self.width = width_array.copy()
        self.nodes = nodes
        self.gravity = float(gravity)
        self.n_wheels = n_wheels = self.radius.size
        r, b = self.radius, self.width

        self._node_map = _node_map(nodes)

        # Soil constants; per-wheel ones spread over the nodes, because same-shape
        # arithmetic is much cheaper than broadcasting.
        self._k = soil.pressure_modulus(b)
        self._inv_r = 1.0 / r
        tan_phi = math.tan(soil.phi)
        self._tan_phi = np.array(tan_phi)
        self._cohesion = np.array(soil.c)
        self._c1, self._c2 = np.array(soil.c1), np.array(soil.c2)
        self._peak_can_pass_entry = soil.c1 + soil.c2 > 1.0  # (c1 + c2 s) clipped to 1
        self._min_slip = np.array(MIN_SLIP)
        self._exponent = np.array(soil.n)
        self._reload_stiffness = np.array(soil.reload_stiffness_Pa_m)
        self._negative_r_over_k_y = -r / soil.lateral_K
        self._r_nodes = np.tile(r, (2 * nodes, 1))
        self._k_front = np.tile(self._k, (nodes, 1))
        self._shear_nodes = np.tile(r / soil.K, (2 * nodes, 1))
        self._rb_nodes = np.tile(r * b, (2 * nodes, 1))
        # Ishigami's bulldozing force per unit length: R_b = d (D1 c + D1 D2 gamma d / 2).
        x_c = math.radians(45.0) - 0.5 * soil.phi
        cot_x_c = 1.0 / math.tan(x_c)
        d1 = cot_x_c + math.tan(x_c + soil.phi)
        d2 = cot_x_c + cot_x_c**2 * tan_phi
        self._bulldoze_linear = np.array(d1 * soil.c)
        self._bulldoze_quadratic = np.array(0.5 * d1 * d2 * soil.density_kg_m3 * self.gravity)
        # Per wheel (integrand, weighted row) sums -> W / (r b), DP / (r b), T / (r^2 b), F_y.
        combine = np.zeros((3, 3, 4))
        combine[0, 0, 0] = combine[1, 1, 0] = 1.0  # sigma cos + tau sin
        combine[1, 0, 1], combine[0, 1, 1] = 1.0, -1.0  # tau cos - sigma sin
        combine[1, 2, 2] = 1.0  # tau
        combine[2, 2, 3] = 1.0  # lateral integrand
        self._combine = combine.reshape(9, 4)
        # Column 3 receives sign(slip angle) on each call.
        scale = np.column_stack((r * b, r * b, r * r * b, np.ones(n_wheels)))
        self._buffers = _Buffers.allocate(n_wheels, nodes, scale)

    def forces(
        self,
        sinkage: ArrayLike,
        slip: ArrayLike,
        slip_angle: ArrayLike,
        rut_depth: ArrayLike | None = None,
    ) -> WheelForces:
        """Soil forces on every wheel.

        Inputs are numbers or arrays of shape (n_wheels,). They are not validated (this
        runs every simulation step): pass finite values.

        Args:
            sinkage: Depth h of each wheel's lowest point below the original
                (undisturbed) soil surface [m]; <= 0 gives zero forces, values above the
                radius are clipped to it.
            slip: Longitudinal slip, driving s = (r omega - v) / (r omega) >= 0,
                skidding s = (r omega - v) / v < 0; values below MIN_SLIP are clipped.
            slip_angle: beta = atan(v_y / v_x) of the wheel centre velocity in the wheel
                frame [rad] (v_x along the heading, v_y along the axle).
            rut_depth: Plastic depth z_f already left in the soil at each wheel's place
                (see :meth:`plastic_depth`) [m]; None or 0 means virgin soil.

        Returns:
            The forces, each of shape (n_wheels,).
        """
        soil, buffers = self.soil, self._buffers
        h = np.minimum(np.maximum(np.asarray(sinkage, dtype=float), _ZERO), self.radius)
        s = np.maximum(np.asarray(slip, dtype=float), self._min_slip)
        beta = np.asarray(slip_angle, dtype=float)

        # Per wheel: the contact angles t_e (entry), t_m (stress peak), t_2 (exit), the
        # velocity ratio nu = v / (r omega) and the lateral displacement rate.
        r_minus_h = np.subtract(self.radius, h, out=buffers.r_minus_h)
        if rut_depth is None:
            cos_entry = r_minus_h * self._inv_r
        else:
            floor = np.maximum(np.asarray(rut_depth, dtype=float), _ZERO)
            offset = np.multiply(floor, self._reload_stiffness, out=buffers.reload_offset)
            # No rut, no reload line (a finite stand-in for -inf keeps the product finite).
            np.copyto(offset, _NO_RELOAD_LINE, where=floor <= 0.0)
            # cos t_e = 1 - (h - z_f) / r, and 1 (no contact) while h <= z_f.
            cos_entry = np.minimum((r_minus_h + floor) * self._inv_r, _ONE_0D)
        entry = np.arccos(cos_entry, out=buffers.t_e)
        peak_fraction = np.maximum(s * self._c2 + self._c1, _ZERO)
        if self._peak_can_pass_entry:
            peak_fraction = np.minimum(peak_fraction, _ONE_0D)
        np.multiply(peak_fraction, entry, out=buffers.t_m)
        if soil.rear_angle_ratio > 0.0:
            np.arccos(_ONE_0D - soil.rear_angle_ratio * (_ONE_0D - cos_entry), out=buffers.t_2)
            np.negative(buffers.t_2, out=buffers.t_2)
        nu = np.subtract(_ONE_0D, s / (_ONE_0D + np.minimum(s, _ZERO)), out=buffers.nu)
        np.multiply(nu, np.sin(entry), out=buffers.nu_sin_t_e)
        if soil.lateral_K_per_rad == 0.0:
            rate_scale = self._negative_r_over_k_y
        else:
            rate_scale = -self.radius / (soil.lateral_K + soil.lateral_K_per_rad * np.abs(beta))
        np.multiply(nu * np.abs(np.tan(beta)), rate_scale, out=buffers.lateral_rate)

        # Per node: weights, angles and the per-wheel values spread over the nodes.
        np.matmul(self._node_map, buffers.ends, out=buffers.mapped)
        np.cos(buffers.angles, out=buffers.trig)
        np.multiply(buffers.trig, buffers.weights_twice, out=buffers.weighted_trig)
        cos, sin = buffers.cos, buffers.sin

        # Normal stress: front half from the depth of each node, rear half mirrored.
        depth = np.multiply(cos, self._r_nodes, out=buffers.depth)
        depth -= buffers.r_minus_h_nodes
        front = np.maximum(buffers.depth_front, _ZERO, out=buffers.sigma_front)
        if soil.n != 1.0:
            np.power(front, self._exponent, out=front)
        front *= self._k_front
        if rut_depth is not None:
            reload = buffers.depth_front * self._reload_stiffness
            reload -= buffers.reload_offset_front
            np.minimum(front, reload, out=front)
        np.copyto(buffers.sigma_rear, buffers.sigma_front_reversed)
        strength = buffers.sigma * self._tan_phi
        strength += self._cohesion

        # Longitudinal shear: j / K = (r / K) [(t_e - theta) - nu (sin t_e - sin theta)].
        shear = buffers.nu_nodes * sin
        shear += buffers.shear_base_nodes
        shear *= self._shear_nodes
        mobilised = np.copysign(shear, _MINUS_ONE)
        np.expm1(mobilised, out=mobilised)
        np.copysign(mobilised, shear, out=mobilised)
        np.multiply(strength, mobilised, out=buffers.tau)

        # Lateral: -(1 - exp(-|j_y| / k_y)) (r b (c + sigma tan phi) + R_b (r - d cos)).
        lateral = buffers.lateral_rate_nodes * buffers.gap_nodes
        np.expm1(lateral, out=lateral)
        lever = depth * cos
        np.subtract(self._r_nodes, lever, out=lever)
        bulldozing = depth * self._bulldoze_quadratic
        bulldozing += self._bulldoze_linear
        bulldozing *= depth
        bulldozing *= lever
        strength *= self._rb_nodes
        bulldozing += strength
        np.multiply(bulldozing, lateral, out=buffers.lateral)

        # One batched product: per wheel, each integrand against cos w, sin w and w.
        sums = np.matmul(buffers.integrands_by_wheel, buffers.node_rows_by_wheel)
        np.sign(beta, out=buffers.lateral_sign)  # the lateral integrand is -|...|
        result = sums.reshape(self.n_wheels, 9) @ self._combine
        result *= buffers.scale
        return WheelForces(
            normal_force=np.maximum(result[:, 0], _ZERO),
            drawbar_pull=result[:, 1],
            lateral_force=result[:, 3],
            resisting_torque=result[:, 2],
            entry_angle=entry.copy(),
            exit_angle=buffers.t_2.copy(),
        )

    def plastic_depth(self, sinkage: ArrayLike, rut_depth: ArrayLike | None = None) -> np.ndarray:
        """Rut depth each wheel leaves behind: its sinkage minus the elastic rebound.

        The soil under the wheel's lowest point is loaded to sigma_max = sigma(h) on the
        pressure-sinkage curve (k h^n on virgin soil, the reload line in a shallow rut)
        and springs back by sigma_max / K_u when the wheel has passed. Feed the result to
        :meth:`SoilGrid.imprint` and, on the next pass, back as ``rut_depth``.

        Args:
            sinkage: As for :meth:`forces` [m].
            rut_depth: Existing rut floor at each wheel's place [m]; None for virgin soil.

        Returns:
            Plastic depth z_f [m], never shallower than ``rut_depth``; shape (n_wheels,).
        """
        stiffness = self.soil.reload_stiffness_Pa_m
        h = np.minimum(np.maximum(np.asarray(sinkage, dtype=float), 0.0), self.radius)
        peak = self._k * h**self.soil.n
        if rut_depth is None:
            floor = np.zeros(self.n_wheels)
        else:
            floor = np.maximum(np.asarray(rut_depth, dtype=float), 0.0)
            peak = np.where(floor > 0.0, np.minimum(peak, stiffness * (h - floor)), peak)
        return np.maximum(h - np.maximum(peak, 0.0) / stiffness, floor)
