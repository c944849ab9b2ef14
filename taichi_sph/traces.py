"""Live traces: named series against time, drawn with GGUI lines in a box of a canvas, with their axes; the ranges
they span, for a caption. At most ``capacity`` points a series: a full history keeps every other point."""

import numpy as np
import taichi as ti

AXIS_COLOUR = (0.0, 0.0, 0.0)


class Traces:
    def __init__(self, colours: dict, box, capacity: int = 512):
        """colours: series name -> (r, g, b); box: (x0, y0, x1, y1) of the canvas, as fractions (y up)."""
        self.names, self.box, self.capacity = tuple(colours), box, capacity
        self.t, self.values = [], {name: [] for name in self.names}
        segments = len(self.names) * (capacity - 1) + 2  # and the two axes
        self.vertices = ti.Vector.field(2, ti.f32, 2 * segments)
        self.colours = ti.Vector.field(3, ti.f32, 2 * segments)
        rgb = [AXIS_COLOUR] * 4 + [colours[name] for name in self.names for _ in range(2 * (capacity - 1))]
        self.colours.from_numpy(np.array(rgb, np.float32))

    def add(self, t: float, values: dict) -> None:
        self.t.append(t)
        for name in self.names:
            self.values[name].append(values[name])
        if len(self.t) > self.capacity:
            self.t = self.t[::2]
            self.values = {name: v[::2] for name, v in self.values.items()}

    def clear(self) -> None:
        self.t.clear()
        for v in self.values.values():
            v.clear()

    def ranges(self):
        """((t first, t last), (low, high)) of the values, 0 included; None before two points."""
        if len(self.t) < 2:
            return None
        every = np.concatenate([self.values[name] for name in self.names])
        return (self.t[0], self.t[-1]), (min(0.0, float(every.min())), max(0.0, float(every.max())))

    def draw(self, canvas) -> None:
        x0, y0, x1, y1 = self.box
        points = np.tile(np.array([x0, y0], np.float32), (self.vertices.shape[0], 1))  # unused: a point on an axis
        points[:4] = [(x0, y0), (x1, y0), (x0, y0), (x0, y1)]
        spans = self.ranges()
        if spans is not None:
            (t0, t1), (low, high) = spans
            x = x0 + (x1 - x0) * (np.asarray(self.t) - t0) / max(t1 - t0, 1e-30)
            for k, name in enumerate(self.names):
                y = y0 + (y1 - y0) * (np.asarray(self.values[name]) - low) / max(high - low, 1e-30)
                line = np.repeat(np.stack([x, y], axis=1), 2, axis=0)[1:-1]  # segment ends: p0 p1, p1 p2, ...
                start = 4 + 2 * k * (self.capacity - 1)
                points[start : start + len(line)] = line
        self.vertices.from_numpy(points)
        canvas.lines(self.vertices, width=0.004, per_vertex_color=self.colours)
