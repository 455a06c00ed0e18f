"""Wind at fixed points for any time: a field evaluated once at the points' every valid time.

A flight planned along a path asks for the wind at the same positions and altitudes many
times, at different times (several speed schedules, the SAP iteration, one plan after another
along the same path). :meth:`weather.WindField.at_points` does the horizontal and vertical
interpolation once, at every valid time of the forecast; a query then only interpolates
linearly in time between the two valid times around it (:meth:`PointSeries.sample`).

On ISA pressure altitude this is the field's own 4-D multilinear interpolation, only in
another order (equal to rounding). On geopotential height the two levels around the altitude
are found on each valid time's column rather than on the time-blended column: within a few
cm/s of ``WindField.sample`` wherever the levels' heights change less over the interval than
their spacing, which is everywhere in a forecast. A point outside the grid or above the top,
or a time outside the forecast, is answered by ``WindField.sample`` itself, which raises the
error naming it.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import TYPE_CHECKING

import numpy as np

from weather import kernel
from weather.grid import FloatArray, IntArray, bracket

if TYPE_CHECKING:
    from weather.field import WindField, WindSample


@dataclass(frozen=True, eq=False)
class PointSeries:
    """u, v [m/s] and T [K] at fixed points for every valid time of ``field``.

    ``lat``, ``lon`` [deg] and ``altitude`` [m] are the points (one shape); ``table`` holds
    (variable, valid time, point) with the points flattened, NaN where a point is out of
    bounds at that time; ``complete`` says there is no such NaN.
    """

    field: WindField
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    table: FloatArray
    complete: bool
    _point_index: dict[tuple[int, ...], IntArray] = dataclass_field(
        default_factory=dict, init=False, compare=False, repr=False
    )

    @classmethod
    def build(
        cls, field: WindField, lat: FloatArray, lon: FloatArray, altitude: FloatArray
    ) -> PointSeries:
        """Evaluate ``field`` at the points at each of its valid times."""
        la, lo, al = (np.ascontiguousarray(a).ravel() for a in (lat, lon, altitude))
        nt, m = field.times.shape[0], la.shape[0]
        s = field.sample(
            np.tile(la, nt), np.tile(lo, nt), np.tile(al, nt), np.repeat(field.times, m),
            bounds="nan",
        )  # fmt: skip
        table = np.stack([s.u, s.v, s.temperature]).reshape(3, nt, m)
        table.flags.writeable = False
        return cls(field, lat, lon, altitude, table, bool(np.all(np.isfinite(table))))

    @property
    def nbytes(self) -> int:
        """Memory held [bytes]."""
        return int(self.table.nbytes + 3 * self.lat.nbytes)

    def sample(self, time: FloatArray) -> WindSample:
        """Wind and temperature at the points at ``time`` [POSIX s].

        ``time`` has the points' shape or one they broadcast to (e.g. several speed schedules
        flown over the same points: a schedule axis where the points have length 1); the
        answer has that shape. In one compiled loop (:func:`weather.kernel.series_at_times`;
        :meth:`_sample_reference` is the numpy formulation, equal to it).
        """
        from weather.field import WindSample

        t = np.asarray(time, dtype=np.float64)
        shape = np.broadcast_shapes(self.lat.shape, t.shape)
        t = np.ascontiguousarray(np.broadcast_to(t, shape)).reshape(-1)
        f = self.field
        point = self._point_index.get(shape)
        if point is None:
            m = self.table.shape[2]
            point = np.ascontiguousarray(
                np.broadcast_to(np.arange(m).reshape(self.lat.shape), shape)
            ).reshape(-1)
            self._point_index[shape] = point
        z = kernel.frozen
        vals, inside = kernel.series_at_times(
            z(self.table), z(f.times), f.time_tolerance, z(point), z(t)
        )
        if not self.complete or not inside:
            # out of bounds somewhere: the field's own query answers or names the point
            return f.sample(self.lat, self.lon, self.altitude, t.reshape(shape))
        return WindSample(
            u=vals[0].reshape(shape), v=vals[1].reshape(shape), temperature=vals[2].reshape(shape)
        )

    def _sample_reference(self, time: FloatArray) -> WindSample:
        """:meth:`sample` in numpy expressions (the reference the kernel is tested against).

        ``time`` has the points' shape or one they broadcast to (e.g. several speed schedules
        flown over the same points: a schedule axis where the points have length 1); the
        answer has that shape.
        """
        from weather.field import WindSample

        t = np.asarray(time, dtype=np.float64)
        shape = np.broadcast_shapes(self.lat.shape, t.shape)
        t = np.ascontiguousarray(np.broadcast_to(t, shape))
        f = self.field
        b = bracket(f.times, t.ravel(), tolerance=f.time_tolerance, step=f.time_step)
        if not self.complete or not np.all(b.inside):
            # out of bounds somewhere: the field's own query answers or names the point
            return f.sample(self.lat, self.lon, self.altitude, t)
        m = self.table.shape[2]
        flat = self.table.reshape(3, -1)
        point = np.broadcast_to(np.arange(m).reshape(self.lat.shape), shape).ravel()
        at = b.i0 * m + point
        if self.table.shape[1] == 1:
            vals = flat[:, at]
        else:
            # (1 - f) a + f b, as the field does, so that valid times return the nodes
            vals = (1.0 - b.frac) * flat[:, at] + b.frac * flat[:, at + m]
        return WindSample(
            u=vals[0].reshape(shape), v=vals[1].reshape(shape), temperature=vals[2].reshape(shape)
        )
